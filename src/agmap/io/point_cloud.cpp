// CGAL's Point_set_3 PLY reader keeps the file's other properties as dynamic property maps and
// its writer writes them all back, so colours, intensities and the like survive a bake.
#include "agmap/io/point_cloud.h"

#include <CGAL/IO/PLY.h>
#include <CGAL/Point_set_3.h>
#include <CGAL/Point_set_3/IO/PLY.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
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

// A PLY header as CGAL's reader will read it, and a walk over the body that bounds every count
// CGAL allocates from (the vertex count it reserves, each list's length) by the bytes that are
// left, before CGAL sees the file. CGAL reads a count past the end of the file as whatever the
// stack held, so running out of data inside an entry is refused here too.
struct PlyProp {
  std::string name;
  int size = 0;        // bytes of a scalar, or of each list item
  int count_size = 0;  // lists: bytes of the count; 0 for scalars
  bool count_signed = false;
};
struct PlyElement {
  std::string name;
  unsigned long long count = 0;
  std::vector<PlyProp> props;
  bool has_list() const {
    for (const PlyProp& p : props)
      if (p.count_size) return true;
    return false;
  }
};

// Bytes of a PLY scalar type, 0 if unknown; `is_int` for the integer types.
int ply_type_size(const std::string& t, bool* is_int = nullptr, bool* is_signed = nullptr) {
  struct T {
    const char *a, *b;
    int size;
    bool integer, sign;
  };
  static const T types[] = {
      {"char", "int8", 1, true, true},      {"uchar", "uint8", 1, true, false},
      {"short", "int16", 2, true, true},    {"ushort", "uint16", 2, true, false},
      {"int", "int32", 4, true, true},      {"uint", "uint32", 4, true, false},
      {"float", "float32", 4, false, true}, {"double", "float64", 8, false, true}};
  for (const T& x : types)
    if (t == x.a || t == x.b) {
      if (is_int) *is_int = x.integer;
      if (is_signed) *is_signed = x.sign;
      return x.size;
    }
  return 0;
}

constexpr size_t kMaxPlyHeaderBytes = size_t(1) << 20;

// Reads a file through a 64 KiB buffer: bytes for binary bodies, whitespace-separated tokens for
// ASCII ones.
class BodyReader {
 public:
  explicit BodyReader(std::istream& in) : in_(in) {}
  bool skip(unsigned long long n) {
    while (n > 0) {
      if (pos_ == end_ && !fill()) return false;
      const size_t k = static_cast<size_t>(std::min<unsigned long long>(n, end_ - pos_));
      pos_ += k;
      n -= k;
    }
    return true;
  }
  bool bytes(unsigned char* out, size_t n) {
    for (size_t i = 0; i < n; ++i) {
      if (pos_ == end_ && !fill()) return false;
      out[i] = static_cast<unsigned char>(buf_[pos_++]);
    }
    return true;
  }
  bool token(std::string& t) {
    t.clear();
    while (true) {
      if (pos_ == end_ && !fill()) return !t.empty();
      const char c = buf_[pos_];
      if (std::isspace(static_cast<unsigned char>(c))) {
        if (!t.empty()) return true;
      } else if (t.size() < 64) {
        t += c;
      }
      ++pos_;
    }
  }
  unsigned long long consumed() const { return consumed_ - (end_ - pos_); }

 private:
  bool fill() {
    in_.read(buf_, sizeof buf_);
    end_ = static_cast<size_t>(in_.gcount());
    pos_ = 0;
    consumed_ += end_;
    return end_ > 0;
  }
  std::istream& in_;
  char buf_[1 << 16];
  size_t pos_ = 0, end_ = 0;
  unsigned long long consumed_ = 0;
};

// Returns the number of entries of the file's "face" element (0 when it has none).
unsigned long long check_ply_layout(const std::string& path, std::istream& in) {
  auto fail = [&](const std::string& problem) { return Error(path + ": " + problem); };
  in.seekg(0, std::ios::end);
  const unsigned long long file_size = static_cast<unsigned long long>(in.tellg());
  in.seekg(0);
  std::vector<PlyElement> elements;
  std::string line;
  bool binary = false, big_endian = false, ended = false;
  size_t line_no = 0;
  unsigned long long header_bytes = 0;
  while (!ended) {
    line.clear();
    for (int c; (c = in.get()) != EOF && c != '\n';) {
      if (++header_bytes > kMaxPlyHeaderBytes)
        throw fail("PLY header: more than " + std::to_string(kMaxPlyHeaderBytes) +
                   " bytes without end_header");
      line += static_cast<char>(c);
    }
    if (!in) throw fail("PLY header: no end_header line");
    ++header_bytes;
    ++line_no;
    std::istringstream iss(line);
    std::string keyword;
    iss >> keyword;
    const std::string where = "PLY header line " + std::to_string(line_no) + ": ";
    if (line_no == 2) {
      std::string format;
      iss >> format;
      if (format == "binary_little_endian" || format == "binary_big_endian")
        binary = true, big_endian = format == "binary_big_endian";
      else if (format != "ascii")
        throw fail(where + "format '" + format.substr(0, 40) + "' is not ascii or binary");
    } else if (keyword == "element") {
      std::string name, count;
      iss >> name >> count;
      if (count.empty() || count.size() > 19 ||
          count.find_first_not_of("0123456789") != std::string::npos)
        throw fail(where + "element '" + name.substr(0, 40) + "' count '" + count.substr(0, 40) +
                   "' is not a whole number");
      for (const PlyElement& e : elements)
        if (e.name == name)  // CGAL's reader asserts on a second vertex element (fuzz_ply)
          throw fail(where + "element '" + name.substr(0, 40) + "' is declared twice");
      elements.push_back(PlyElement{name, std::stoull(count), {}});
    } else if (keyword == "format") {
      throw fail(where + "a second format line");
    } else if (keyword == "property") {
      if (elements.empty()) throw fail(where + "a property before any element");
      std::string type, name;
      iss >> type;
      PlyProp prop;
      if (type == "list") {
        std::string count_type, item_type;
        iss >> count_type >> item_type >> name;
        bool is_int = false;
        prop.count_size = ply_type_size(count_type, &is_int, &prop.count_signed);
        if (!prop.count_size || !is_int)
          throw fail(where + "list '" + name.substr(0, 40) + "' count type '" +
                     count_type.substr(0, 40) + "' is not an integer type");
        prop.size = ply_type_size(item_type);
        if (!prop.size)
          throw fail(where + "list '" + name.substr(0, 40) + "' has unknown item type '" +
                     item_type.substr(0, 40) + "'");
      } else {
        iss >> name;
        prop.size = ply_type_size(type);
        if (!prop.size)
          throw fail(where + "property '" + name.substr(0, 40) + "' has unknown type '" +
                     type.substr(0, 40) + "'");
      }
      prop.name = name.substr(0, 40);
      elements.back().props.push_back(prop);
    } else if (keyword == "end_header") {
      ended = true;
    }
  }

  // Every entry takes at least this much: binary, its scalars and list counts; ASCII, one digit
  // and one separator per value. An element without properties still counts 1 byte per entry.
  const unsigned long long body = file_size > header_bytes ? file_size - header_bytes : 0;
  unsigned long long left = body;
  bool lists = false;
  for (const PlyElement& e : elements) {
    unsigned long long entry = 0;
    for (const PlyProp& p : e.props) entry += binary ? (p.count_size ? p.count_size : p.size) : 2;
    entry = std::max<unsigned long long>(entry, 1);
    // ASCII: the last value of the file needs no separator after it.
    const unsigned long long room = binary ? left : left + 1;
    if (e.count > room / entry)
      throw fail("element '" + e.name.substr(0, 40) + "' count " + std::to_string(e.count) +
                 " needs at least " +
                 std::to_string(static_cast<unsigned long long>(
                     std::min(1.8e19, double(e.count) * double(entry)))) +
                 " bytes, the file has " + std::to_string(left) + " left after its header" +
                 (left < body ? " and the elements before it" : ""));
    left -= std::min(left, e.count * entry);
    lists = lists || e.has_list();
  }
  unsigned long long faces = 0;
  for (const PlyElement& e : elements)
    if (e.name == "face") faces = e.count;
  if (!lists) {
    in.clear();
    return faces;
  }

  // Lists: walk the body as CGAL will, checking each list's length against what is left.
  in.clear();
  in.seekg(static_cast<std::streamoff>(header_bytes));
  BodyReader r(in);
  std::string tok;
  for (const PlyElement& e : elements) {
    if (binary && !e.has_list()) {
      unsigned long long entry = 0;
      for (const PlyProp& p : e.props) entry += p.size;
      if (!r.skip(e.count * entry)) break;  // a short scalar element: CGAL fails cleanly on it
      continue;
    }
    for (unsigned long long j = 0; j < e.count; ++j)
      for (const PlyProp& p : e.props) {
        auto entry = [&]() {
          return "element '" + e.name.substr(0, 40) + "' entry " + std::to_string(j);
        };
        if (!p.count_size) {
          if (binary ? !r.skip(static_cast<unsigned long long>(p.size)) : !r.token(tok))
            throw fail("truncated PLY: " + entry() + " runs past the end of the file");
          continue;
        }
        auto who = [&]() { return entry() + ": list '" + p.name + "'"; };
        long double n = 0;
        if (binary) {
          unsigned char b[4] = {0, 0, 0, 0};
          if (!r.bytes(b, static_cast<size_t>(p.count_size)))
            throw fail("truncated PLY: " + who() + " count runs past the end of the file");
          if (big_endian) std::reverse(b, b + p.count_size);
          uint32_t u = 0;
          std::memcpy(&u, b, static_cast<size_t>(p.count_size));  // little-endian host
          if (p.count_signed) {
            const int shift = 32 - 8 * p.count_size;
            n = static_cast<int32_t>(u << shift) >> shift;
          } else {
            n = u;
          }
        } else {
          if (!r.token(tok))
            throw fail("truncated PLY: " + who() + " count runs past the end of the file");
          // As istream >> reads it: an optional sign and the digits that follow.
          size_t k = tok[0] == '-' || tok[0] == '+' ? 1 : 0;
          for (; k < tok.size() && std::isdigit(static_cast<unsigned char>(tok[k])); ++k)
            n = n * 10 + (tok[k] - '0');
          if (tok[0] == '-') n = -n;
        }
        if (n < 0)
          throw fail(who() + " count " + std::to_string(static_cast<long long>(n)) +
                     " is negative");
        const unsigned long long remaining = body - std::min(body, r.consumed());
        const unsigned long long item = binary ? static_cast<unsigned long long>(p.size) : 2;
        if (n > static_cast<long double>((remaining + (binary ? 0 : 1)) / item))
          throw fail(
              who() + " count " +
              std::to_string(static_cast<unsigned long long>(std::min<long double>(n, 1.8e19L))) +
              " needs more bytes than the " + std::to_string(remaining) + " left in the file");
        const unsigned long long items = static_cast<unsigned long long>(n);
        if (binary) {
          if (!r.skip(items * item))
            throw fail("truncated PLY: " + who() + " runs past the end of the file");
        } else {
          for (unsigned long long i = 0; i < items; ++i)
            if (!r.token(tok))
              throw fail("truncated PLY: " + who() + " runs past the end of the file");
        }
      }
  }
  in.clear();
  return faces;
}

// The face element of a PLY mesh, a second pass over the file with CGAL's polygon-soup reader
// (Point_set_3's reads the vertices alone); polygons become fans of triangles for the solve.
void read_ply_faces(const std::string& path, std::istream& in, PlyAsset& asset) {
  in.clear();
  in.seekg(0);
  std::vector<Kernel::Point_3> points;
  std::vector<std::vector<std::size_t>> polygons;
  bool ok = false;
  {
    SilenceCerr quiet;
    try {
      ok = CGAL::IO::read_PLY(in, points, polygons);
    } catch (const std::exception&) {  // CGAL's assertions throw on inputs its reader rejects
      ok = false;
    }
  }
  if (!ok) throw Error(path + ": malformed PLY face element");
  const size_t n = static_cast<size_t>(asset.cloud.P.rows());
  size_t triangles = 0;
  for (size_t f = 0; f < polygons.size(); ++f) {
    if (polygons[f].size() < 3)
      throw Error(path + ": face " + std::to_string(f) + " has " +
                  std::to_string(polygons[f].size()) + " vertices (a face needs 3 or more)");
    for (std::size_t v : polygons[f])
      if (v >= n)
        throw Error(path + ": face " + std::to_string(f) + " uses vertex " + std::to_string(v) +
                    ", the file has " + std::to_string(n));
    triangles += polygons[f].size() - 2;
  }
  asset.faces.resize(polygons.size());
  asset.triangles.resize(static_cast<Eigen::Index>(triangles), 3);
  Eigen::Index t = 0;
  for (size_t f = 0; f < polygons.size(); ++f) {
    const std::vector<std::size_t>& poly = polygons[f];
    asset.faces[f].assign(poly.begin(), poly.end());
    for (size_t k = 1; k + 1 < poly.size(); ++k)
      asset.triangles.row(t++) << static_cast<int>(poly[0]), static_cast<int>(poly[k]),
          static_cast<int>(poly[k + 1]);
  }
}

// A PLY's face element after the vertices CGAL's Point_set_3 writer wrote (`text`, a whole file),
// in the same encoding: the header gains the element, the body its lists.
std::string with_faces(std::string text, const std::vector<std::vector<int>>& faces, bool binary) {
  const std::string end = "end_header\n";
  const size_t at = text.find(end);
  if (at == std::string::npos) return text;
  size_t longest = 0;
  for (const std::vector<int>& f : faces) longest = std::max(longest, f.size());
  const bool wide = longest > 255;  // a count that does not fit uchar: int counts
  text.insert(at, "element face " + std::to_string(faces.size()) + "\nproperty list " +
                      (wide ? "int" : "uchar") + " int vertex_indices\n");
  std::string body;
  for (const std::vector<int>& f : faces) {
    if (binary) {
      if (wide) {
        const int32_t count = static_cast<int32_t>(f.size());
        body.append(reinterpret_cast<const char*>(&count), 4);
      } else {
        body += static_cast<char>(static_cast<unsigned char>(f.size()));
      }
      for (int v : f) {
        const int32_t x = v;  // little-endian host, as CGAL writes binary_little_endian
        body.append(reinterpret_cast<const char*>(&x), 4);
      }
    } else {
      body += std::to_string(f.size());
      for (int v : f) body += " " + std::to_string(v);
      body += "\n";
    }
  }
  return text + body;
}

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
  const unsigned long long face_count = check_ply_layout(path, in);
  in.clear();
  in.seekg(0);
  auto doc = std::make_shared<PlyDocument>();
  bool ok = false;
  {
    SilenceCerr quiet;
    try {
      ok = CGAL::IO::read_PLY(in, doc->points, doc->comments);
    } catch (const std::exception&) {  // CGAL's assertions throw on inputs its reader rejects
      ok = false;
    }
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
  if (face_count > 0) read_ply_faces(path, in, asset);
  asset.document = doc;
  return asset;
}

void write_ply(const PlyAsset& asset, const std::vector<PlyProperty>& properties,
               const std::string& path) {
  PointSet points = asset.document->points;  // a copy: the loaded asset stays as it was read
  for (const auto& prop : properties) {
    if (prop.values.size() != points.size())
      throw Error(path + ": property " + prop.name + " has " + std::to_string(prop.values.size()) +
                  " values for " + std::to_string(points.size()) + " points");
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
    if (asset.faces.empty()) {
      CGAL::IO::set_mode(out, asset.binary ? CGAL::IO::BINARY : CGAL::IO::ASCII);
      if (!asset.binary) out.precision(9);
      ok = CGAL::IO::write_PLY(out, points, asset.document->comments) && out.good();
    } else {  // a mesh: the vertices as CGAL writes them, then the faces as they were read
      std::ostringstream vertices(std::ios::binary);
      CGAL::IO::set_mode(vertices, asset.binary ? CGAL::IO::BINARY : CGAL::IO::ASCII);
      if (!asset.binary) vertices.precision(9);
      ok = CGAL::IO::write_PLY(vertices, points, asset.document->comments);
      if (ok) out << with_faces(vertices.str(), asset.faces, asset.binary);
      ok = ok && out.good();
    }
  }
  std::error_code ec;
  if (ok) fs::rename(tmp, path, ec);
  if (!ok || ec) {
    fs::remove(tmp, ec);
    throw Error(path + ": writing the PLY file failed");
  }
}

}  // namespace agmap
