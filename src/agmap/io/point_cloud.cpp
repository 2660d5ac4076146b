// CGAL's Point_set_3 PLY reader keeps the file's other properties as dynamic property maps and
// its writer writes them all back, so colours, intensities and the like survive a bake.
#include "agmap/io/point_cloud.h"

#include <CGAL/Point_set_3.h>
#include <CGAL/Point_set_3/IO/PLY.h>
#include <CGAL/Simple_cartesian.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "agmap/error.h"

namespace agmap {

using Kernel = CGAL::Simple_cartesian<double>;
using PointSet = CGAL::Point_set_3<Kernel::Point_3, Kernel::Vector_3>;

struct PlyDocument {
  PointSet points;
  std::string comments;
};

namespace {

namespace fs = std::filesystem;

// CGAL's reader reports some problems on std::cerr; agmap reports one line of its own instead.
struct SilenceCerr {
  std::ostringstream sink;  // declared first: it must exist before old's initialiser uses it
  std::streambuf* old;
  SilenceCerr() : old(std::cerr.rdbuf(sink.rdbuf())) {}
  ~SilenceCerr() { std::cerr.rdbuf(old); }
};

}  // namespace

PlyAsset load_ply(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path + ": no such file");
  if (!fs::is_regular_file(path, ec)) throw Error(path + ": not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot be read");
  std::string magic, format_line;
  std::getline(in, magic);
  std::getline(in, format_line);
  if (magic.rfind("ply", 0) != 0) throw Error(path + ": not a PLY file (no 'ply' header)");
  PlyAsset asset;
  asset.path = path;
  asset.binary = format_line.find("binary") != std::string::npos;
  in.clear();
  in.seekg(0);
  auto doc = std::make_shared<PlyDocument>();
  bool ok = false;
  {
    SilenceCerr quiet;
    ok = CGAL::IO::read_PLY(in, doc->points, doc->comments);
  }
  if (!ok) throw Error(path + ": malformed PLY (truncated data or a bad header)");
  const size_t n = doc->points.size();
  if (n == 0) throw Error(path + ": the PLY file has no vertices");
  asset.cloud.P.resize(static_cast<Eigen::Index>(n), 3);
  size_t i = 0;
  for (auto it = doc->points.begin(); it != doc->points.end(); ++it, ++i) {
    const auto& p = doc->points.point(*it);
    asset.cloud.P.row(i) << p.x(), p.y(), p.z();
    if (!asset.cloud.P.row(i).allFinite())
      throw Error(path + ": vertex " + std::to_string(i) + " has a non-finite coordinate");
  }
  if (doc->points.has_normal_map()) {
    asset.cloud.N.resize(static_cast<Eigen::Index>(n), 3);
    i = 0;
    for (auto it = doc->points.begin(); it != doc->points.end(); ++it, ++i) {
      const auto& v = doc->points.normal(*it);
      Eigen::Vector3d nv(v.x(), v.y(), v.z());
      const double len = nv.norm();
      if (!(len > 0) || !std::isfinite(len))
        throw Error(path + ": vertex " + std::to_string(i) + " has a zero or non-finite normal");
      asset.cloud.N.row(i) = (nv / len).transpose();
    }
  }
  asset.document = doc;
  return asset;
}

void write_ply(const PlyAsset& asset, const std::vector<PlyProperty>& properties, const std::string& path) {
  PointSet points = asset.document->points;  // a copy: the loaded asset stays as it was read
  for (const auto& prop : properties) {
    if (prop.values.size() != points.size())
      throw Error(path + ": property " + prop.name + " has " + std::to_string(prop.values.size()) + " values for " +
                  std::to_string(points.size()) + " points");
    auto added = points.add_property_map<float>(prop.name, 0.0f);
    auto map = added.first;
    if (!added.second) map = points.property_map<float>(prop.name).first;
    size_t i = 0;
    for (auto it = points.begin(); it != points.end(); ++it, ++i) {
      const double v = prop.values[i];
      map[*it] = std::isfinite(v) ? static_cast<float>(v) : std::numeric_limits<float>::quiet_NaN();
    }
  }
  const fs::path tmp = path + ".agmap-tmp";
  bool ok = false;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path + ": cannot be written");
    CGAL::IO::set_mode(out, asset.binary ? CGAL::IO::BINARY : CGAL::IO::ASCII);
    if (!asset.binary) out.precision(9);
    ok = CGAL::IO::write_PLY(out, points, asset.document->comments) && out.good();
  }
  std::error_code ec;
  if (ok) fs::rename(tmp, path, ec);
  if (!ok || ec) {
    fs::remove(tmp, ec);
    throw Error(path + ": writing the PLY file failed");
  }
}

}  // namespace agmap
