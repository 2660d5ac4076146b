#include "agmap/io/point_cloud.h"

#include <CGAL/Point_set_3.h>
#include <CGAL/Point_set_3/IO/PLY.h>
#include <CGAL/Simple_cartesian.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include "agmap/error.h"
#include "support/paths.h"

using namespace agmap;

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using PointSet = CGAL::Point_set_3<Kernel::Point_3, Kernel::Vector_3>;

const int kPoints = 5;

// A PLY of 5 points with normals and a uchar colour, ASCII or binary little endian, by hand.
void write_test_ply(const std::string& path, bool binary) {
  std::ofstream out(path, std::ios::binary);
  out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii")
      << " 1.0\ncomment made by a test\n"
      << "element vertex " << kPoints << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "property float nx\nproperty float ny\nproperty float nz\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  for (int i = 0; i < kPoints; ++i) {
    const float f[6] = {float(i), float(2 * i), 0.5f, 0, 0, 2};
    const unsigned char c[3] = {static_cast<unsigned char>(10 * i), 200,
                                static_cast<unsigned char>(255 - i)};
    if (binary) {
      out.write(reinterpret_cast<const char*>(f), sizeof f);
      out.write(reinterpret_cast<const char*>(c), sizeof c);
    } else {
      out << f[0] << ' ' << f[1] << ' ' << f[2] << ' ' << f[3] << ' ' << f[4] << ' ' << f[5] << ' '
          << int(c[0]) << ' ' << int(c[1]) << ' ' << int(c[2]) << '\n';
    }
  }
}

std::string header_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line, header;
  while (std::getline(in, line) && line != "end_header") header += line + "\n";
  return header;
}

}  // namespace

TEST_CASE("load_ply / write_ply: ASCII and binary round trips keep colours and add ag_distance") {
  const std::string dir = test::scratch_dir("io_point_cloud");
  for (bool binary : {false, true}) {
    const std::string in = dir + (binary ? "/bin.ply" : "/ascii.ply"),
                      out = dir + (binary ? "/bin_out.ply" : "/ascii_out.ply");
    write_test_ply(in, binary);
    const PlyAsset asset = load_ply(in);
    REQUIRE(asset.binary == binary);
    REQUIRE(asset.cloud.P.rows() == kPoints);
    REQUIRE(asset.cloud.N.rows() == kPoints);
    for (int i = 0; i < kPoints; ++i) {
      REQUIRE(asset.cloud.P(i, 0) == i);
      REQUIRE(asset.cloud.P(i, 1) == 2 * i);
      REQUIRE(asset.cloud.N(i, 2) == 1.0);  // normalised on load
    }
    // Unreached (non-finite) values become NaN; CGAL's ASCII reader cannot parse "nan", so only
    // the binary case carries one (see the report of issue 9).
    std::vector<double> d = {0, 1.5, 2.25, binary ? std::numeric_limits<double>::infinity() : 3.0,
                             4};
    write_ply(asset, {{"ag_distance", d}}, out);
    REQUIRE_FALSE(std::filesystem::exists(out + ".agmap-tmp"));
    const std::string header = header_of(out);
    INFO(header);
    REQUIRE(header.find(binary ? "format binary_little_endian" : "format ascii") !=
            std::string::npos);
    REQUIRE(header.find("property uchar red") != std::string::npos);
    REQUIRE(header.find("property float ag_distance") != std::string::npos);
    // Read back with CGAL itself: every property and value is there.
    PointSet ps;
    std::ifstream back(out, std::ios::binary);
    REQUIRE(CGAL::IO::read_PLY(back, ps));
    REQUIRE(ps.size() == size_t(kPoints));
    REQUIRE(ps.has_normal_map());
    auto red = ps.property_map<unsigned char>("red");
    auto green = ps.property_map<unsigned char>("green");
    auto blue = ps.property_map<unsigned char>("blue");
    auto dist = ps.property_map<float>("ag_distance");
    REQUIRE(red.second);
    REQUIRE(green.second);
    REQUIRE(blue.second);
    REQUIRE(dist.second);
    int i = 0;
    for (auto it = ps.begin(); it != ps.end(); ++it, ++i) {
      REQUIRE(ps.point(*it).x() == i);
      REQUIRE(int(red.first[*it]) == 10 * i);
      REQUIRE(int(green.first[*it]) == 200);
      REQUIRE(int(blue.first[*it]) == 255 - i);
      if (i == 3 && binary)
        REQUIRE(std::isnan(dist.first[*it]));
      else
        REQUIRE(dist.first[*it] == Approx(d[i]));
    }
    // The loaded asset is untouched by the write, and loading the output again works.
    REQUIRE(load_ply(out).cloud.P.rows() == kPoints);
    REQUIRE_THROWS_AS(write_ply(asset, {{"ag_distance", {1.0}}}, dir + "/short.ply"), Error);
    REQUIRE_FALSE(std::filesystem::exists(dir + "/short.ply"));
  }
}

TEST_CASE("load_ply: no normals, malformed and missing files") {
  const std::string dir = test::scratch_dir("io_point_cloud_bad");
  {
    std::ofstream out(dir + "/plain.ply");
    out << "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double "
           "y\nproperty double z\n"
           "end_header\n0 0 0\n1 0 0\n0 1 0\n";
  }
  const PlyAsset plain = load_ply(dir + "/plain.ply");
  REQUIRE(plain.cloud.P.rows() == 3);
  REQUIRE(plain.cloud.N.rows() == 0);
  {
    std::ofstream out(dir + "/notply.ply");
    out << "solid x\n";
  }
  REQUIRE_THROWS_AS(load_ply(dir + "/notply.ply"), Error);
  REQUIRE_THROWS_AS(load_ply(dir + "/missing.ply"), Error);
  {
    std::ofstream out(dir + "/empty.ply");
    out << "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty "
           "float z\nend_header\n";
  }
  REQUIRE_THROWS_AS(load_ply(dir + "/empty.ply"), Error);
}

TEST_CASE("load_ply / write_ply: a PLY mesh keeps its faces, polygons as fans for the solve") {
  const std::string dir = test::scratch_dir("io_point_cloud_faces");
  // A unit square as one quad plus a triangle on its top edge, 5 vertices with a colour each.
  const std::string vertices = "0 0 0 10\n1 0 0 20\n1 1 0 30\n0 1 0 40\n0.5 2 0 50\n";
  const std::string header =
      "element vertex 5\nproperty float x\nproperty float y\nproperty float z\nproperty uchar "
      "red\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n";
  for (bool binary : {false, true}) {
    INFO((binary ? "binary" : "ascii"));
    const std::string in = dir + (binary ? "/bin.ply" : "/ascii.ply");
    {
      std::ofstream out(in, std::ios::binary);
      out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\n" << header;
      if (!binary) {
        out << vertices << "4 0 1 2 3\n3 3 2 4\n";
      } else {
        const float p[5][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5f, 2, 0}};
        for (int i = 0; i < 5; ++i) {
          out.write(reinterpret_cast<const char*>(p[i]), sizeof p[i]);
          out.put(static_cast<char>(10 * (i + 1)));
        }
        const std::vector<std::vector<int32_t>> faces = {{0, 1, 2, 3}, {3, 2, 4}};
        for (const auto& f : faces) {
          out.put(static_cast<char>(f.size()));
          out.write(reinterpret_cast<const char*>(f.data()), 4 * f.size());
        }
      }
    }
    const PlyAsset a = load_ply(in);
    REQUIRE(a.cloud.P.rows() == 5);
    REQUIRE(a.faces == std::vector<std::vector<int>>{{0, 1, 2, 3}, {3, 2, 4}});
    REQUIRE(a.triangles.rows() == 3);  // the quad as the fan (0 1 2) (0 2 3)
    CHECK(a.triangles.row(0) == Eigen::RowVector3i(0, 1, 2));
    CHECK(a.triangles.row(1) == Eigen::RowVector3i(0, 2, 3));
    CHECK(a.triangles.row(2) == Eigen::RowVector3i(3, 2, 4));

    // Written back: the faces as they were, the colours, the new property, the same encoding;
    // CGAL's polygon-soup reader (another reader than the Point_set_3 one) reads them too.
    const std::string out = dir + (binary ? "/bin_out.ply" : "/ascii_out.ply");
    write_ply(a, {{"ag_distance", {0, 1, 2, 3, 4}}}, out);
    const PlyAsset b = load_ply(out);
    CHECK(b.binary == binary);
    CHECK(b.faces == a.faces);
    CHECK(b.cloud.P == a.cloud.P);
    CHECK(header_of(out).find("element face 2\nproperty list uchar int vertex_indices\n") !=
          std::string::npos);
    PointSet ps;
    std::ifstream back(out, std::ios::binary);
    REQUIRE(CGAL::IO::read_PLY(back, ps));
    auto red = ps.property_map<unsigned char>("red");
    auto dist = ps.property_map<float>("ag_distance");
    REQUIRE(red.second);
    REQUIRE(dist.second);
    int i = 0;
    for (auto it = ps.begin(); it != ps.end(); ++it, ++i) {
      CHECK(int(red.first[*it]) == 10 * (i + 1));
      CHECK(dist.first[*it] == float(i));
    }
  }

  // Faces that name no vertex, or fewer than three, are refused with the face's number.
  std::ofstream(dir + "/far.ply") << "ply\nformat ascii 1.0\n"
                                  << header << vertices << "4 0 1 2 3\n3 3 2 5\n";
  REQUIRE_THROWS_WITH(load_ply(dir + "/far.ply"),
                      dir + "/far.ply: face 1 uses vertex 5, the file has 5");
  std::ofstream(dir + "/two.ply") << "ply\nformat ascii 1.0\n"
                                  << header << vertices << "4 0 1 2 3\n2 3 2\n";
  REQUIRE_THROWS_WITH(load_ply(dir + "/two.ply"),
                      dir + "/two.ply: face 1 has 2 vertices (a face needs 3 or more)");
}
