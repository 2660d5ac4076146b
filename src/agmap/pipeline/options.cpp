#include "agmap/pipeline/options.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <sstream>

#include "agmap/error.h"
#include "agmap/pipeline/texture.h"
#include "agmap/speed/curvature_speed.h"

namespace agmap {
namespace {

using json = nlohmann::json;
using Setter = std::function<void(BakeSettings&, const json&)>;
using Getter = std::function<json(const BakeSettings&)>;

struct Entry {
  OptionSpec spec;
  Setter set;
  Getter get;  // the value as apply_option takes it; null where unset
};

json points_json(const std::vector<Eigen::Vector3d>& points) {
  json out = json::array();
  for (const auto& p : points) out.push_back({p.x(), p.y(), p.z()});
  return out;
}

std::vector<long long> to_integers(const json& v) {
  std::vector<long long> out;
  for (const auto& e : v) out.push_back(e.get<long long>());
  return out;
}
std::vector<double> to_numbers(const json& v) {
  std::vector<double> out;
  for (const auto& e : v) out.push_back(e.get<double>());
  return out;
}

const std::vector<Entry>& table() {
  using K = OptionKind;
  static const std::vector<Entry> entries = {
      // Sources
      {{"source-vertex",
        K::integer_list,
        "Source vertex in the input's numbering (OBJ: file order; glTF: meshes, then triangle "
        "primitives, as stored, then the POINTS primitives' points), 0-based; repeatable",
        {},
        0},
       [](BakeSettings& s, const json& v) {
         auto a = to_integers(v);
         s.source_vertex.insert(s.source_vertex.end(), a.begin(), a.end());
       },
       [](const BakeSettings& s) { return json(s.source_vertex); }},
      {{"source-point",
        K::point_list,
        "Source at the vertex or point nearest to X,Y,Z (mesh-local coordinates; for a "
        "--point-clouds scene cloud, world coordinates); repeatable",
        {}},
       [](BakeSettings& s, const json& v) {
         for (const auto& p : v)
           s.source_point.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
       },
       [](const BakeSettings& s) { return points_json(s.source_point); }},
      {{"source-boundary", K::flag, "Every boundary vertex is a source", {}},
       [](BakeSettings& s, const json& v) { s.source_boundary = v.get<bool>(); },
       [](const BakeSettings& s) { return json(s.source_boundary); }},
      {{"source-attribute",
        K::text,
        "The vertices where this vertex attribute (e.g. _SOURCE) is above 0.5 are sources",
        {}},
       [](BakeSettings& s, const json& v) { s.source_attribute = v.get<std::string>(); },
       [](const BakeSettings& s) { return json(s.source_attribute); }},
      {{"source-per-part",
        K::flag,
        "Put a source on every part (connected piece of a mesh or cloud) that has none: its vertex "
        "nearest the first --source-point, else its first vertex",
        {}},
       [](BakeSettings& s, const json& v) { s.source_per_part = v.get<bool>(); },
       [](const BakeSettings& s) { return s.source_per_part ? json(true) : json(); }},
      // Speed and solver
      {{"metric",
        K::choice,
        "Speed function",
        {"euclidean", "l1", "curvature", "curvature-variation"}},
       [](BakeSettings& s, const json& v) { s.metric = parse_metric(v.get<std::string>()); },
       [](const BakeSettings& s) { return json(metric_name(s.metric)); }},
      {{"frame-axis",
        K::choice,
        "l1 metric: the world axis whose tangent projection is e1",
        {"x", "y", "z"}},
       [](BakeSettings& s, const json& v) { s.frame_axis = v.get<std::string>()[0] - 'x'; },
       [](const BakeSettings& s) { return json(std::string(1, char('x' + s.frame_axis))); }},
      {{"B",
        K::number,
        "Dimensionless B of the curvature speeds (eqs. 7, 9), relative to the bounding-box "
        "diagonal",
        {},
        0,
        1e6},
       [](BakeSettings& s, const json& v) { s.B = v.get<double>(); },
       [](const BakeSettings& s) { return s.B ? json(*s.B) : json(); }},
      {{"anisotropy",
        K::number,
        "Choose B so that the speed's anisotropy ratio gamma reaches this",
        {},
        1,
        1000},
       [](BakeSettings& s, const json& v) { s.anisotropy = v.get<double>(); },
       [](const BakeSettings& s) { return s.anisotropy ? json(*s.anisotropy) : json(); }},
      {{"solver",
        K::choice,
        "ti: triangulation-invariant (the paper's); ts: on the mesh's own triangles",
        {"ti", "ts"}},
       [](BakeSettings& s, const json& v) {
         s.solver = v.get<std::string>() == "ts" ? SolverKind::ts : SolverKind::ti;
       },
       [](const BakeSettings& s) { return json(s.solver == SolverKind::ts ? "ts" : "ti"); }},
      {{"sigma",
        K::number,
        "sigma of eq. (4): the neighbourhood radius in local sample spacings",
        {},
        1e-3,
        100},
       [](BakeSettings& s, const json& v) { s.sigma = v.get<double>(); },
       [](const BakeSettings& s) { return json(s.sigma); }},
      {{"neighbors",
        K::integer,
        "n_i of eq. (4): the vertices that define the local sample spacing",
        {},
        3,
        100000},
       [](BakeSettings& s, const json& v) { s.neighbors = v.get<int>(); },
       [](const BakeSettings& s) { return json(s.neighbors); }},
      {{"global-h",
        K::flag,
        "Use the paper's single h = max_i h_i instead of a per-vertex h_i",
        {}},
       [](BakeSettings& s, const json& v) { s.global_h = v.get<bool>(); },
       [](const BakeSettings& s) { return json(s.global_h); }},
      {{"no-front-chords",
        K::flag,
        "TI: eq. (5) on the accepted front's segments alone, as the paper does, without agmap's "
        "front chords (more error, less time)",
        {}},
       [](BakeSettings& s, const json& v) { s.front_chords = !v.get<bool>(); },
       [](const BakeSettings& s) { return s.front_chords ? json() : json(true); }},
      {{"near-front",
        K::choice,
        "TI near-front radius: global (default: the paper's gamma = f_max / f_min of the whole "
        "surface) or local (per vertex, the speeds' ratio over the ball it can be reached from: "
        "a smaller near front, a slightly less accurate map; docs/cli.md)",
        {"global", "local"}},
       [](BakeSettings& s, const json& v) {
         s.near_front = v.get<std::string>() == "local" ? NearFront::local : NearFront::global;
       },
       [](const BakeSettings& s) {
         return s.near_front == NearFront::local ? json("local") : json();
       }},
      {{"weld-tolerance",
        K::number,
        "Weld tolerance relative to each mesh's bounding-box diagonal",
        {},
        0,
        0.1},
       [](BakeSettings& s, const json& v) { s.weld_tolerance = v.get<double>(); },
       [](const BakeSettings& s) { return json(s.weld_tolerance); }},
      {{"as-points",
        K::flag,
        "Treat the mesh's welded vertices as a point cloud (Euclidean neighbourhoods, estimated "
        "normals); a .ply input always is one",
        {}},
       [](BakeSettings& s, const json& v) { s.as_points = v.get<bool>(); },
       [](const BakeSettings& s) { return s.as_points ? json(true) : json(); }},
      {{"point-clouds",
        K::choice,
        "How a glTF's POINTS primitives form clouds: scene (default: all of them as one cloud, in "
        "world coordinates), mesh (one per mesh, mesh-local) or primitive (one per primitive)",
        {"scene", "mesh", "primitive"}},
       [](BakeSettings& s, const json& v) {
         const std::string g = v.get<std::string>();
         s.point_clouds = g == "mesh"        ? PointCloudGrouping::mesh
                          : g == "primitive" ? PointCloudGrouping::primitive
                                             : PointCloudGrouping::scene;
       },
       [](const BakeSettings& s) {
         return s.point_clouds == PointCloudGrouping::scene
                    ? json()
                    : json(s.point_clouds == PointCloudGrouping::mesh ? "mesh" : "primitive");
       }},
      // Side outputs
      {{"dump-values",
        K::path,
        "Write one value per input vertex (%.9g; -1, or --unreached-value, where no source "
        "reaches); '-': stdout",
        {}},
       [](BakeSettings& s, const json& v) { s.dump_values = v.get<std::string>(); },
       [](const BakeSettings& s) { return json(s.dump_values); }},
      {{"report",
        K::path,
        "Write a JSON report: settings, counts, h, gamma, timings; '-': stdout",
        {}},
       [](BakeSettings& s, const json& v) { s.report = v.get<std::string>(); },
       [](const BakeSettings& s) { return json(s.report); }},
      {{"write-curvature",
        K::flag,
        "Add _AG_KMIN, _AG_KMAX (FLOAT) and _AG_KDIR_MAX (VEC3): the principal curvatures and the "
        "direction of k_max",
        {}},
       [](BakeSettings& s, const json& v) { s.write_curvature = v.get<bool>(); },
       [](const BakeSettings& s) { return json(s.write_curvature); }},
      // A number, or the word nan. The default (-1) is not recorded, so that fingerprints and
      // extras of bakes that never set it stay what they were.
      {{"unreached-value",
        K::number,
        "What _AG_DISTANCE, PLY ag_distance, --dump-values and float textures store where no "
        "source reaches (default -1; _AG_REACHED marks the real values); nan for NaN",
        {"nan"}},
       [](BakeSettings& s, const json& v) {
         s.unreached_value =
             v.is_string() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>();
       },
       [](const BakeSettings& s) {
         if (std::isnan(s.unreached_value)) return json("nan");
         return s.unreached_value == kDefaultUnreachedValue ? json() : json(s.unreached_value);
       }},
      // Curves
      {{"curves-json",
        K::path,
        "Write every curve as JSON polylines (points, values, kind, level or source; a glTF POINTS "
        "cloud's curves name their \"cloud\" and \"coordinates\" instead of a mesh); the only "
        "place a PLY cloud's curves go; '-': stdout",
        {}},
       [](BakeSettings& s, const json& v) { s.curves_json = v.get<std::string>(); },
       [](const BakeSettings& s) { return json(s.curves_json); }},
      {{"isocontours",
        K::integer,
        "N isocontours at evenly spaced levels inside the reached range (clouds too: glTF line "
        "nodes, or --curves-json for PLY)",
        {},
        0,
        100000},
       [](BakeSettings& s, const json& v) { s.isocontours = v.get<int>(); },
       [](const BakeSettings& s) { return json(s.isocontours); }},
      {{"levels", K::number_list, "Isocontours at these levels (comma-separated)", {}},
       [](BakeSettings& s, const json& v) { s.levels = to_numbers(v); },
       [](const BakeSettings& s) { return json(s.levels); }},
      {{"path-from",
        K::integer_list,
        "Trace an AG path back to a source from this input vertex, numbered as --source-vertex "
        "(glTF POINTS: the points after the triangle vertices; a PLY cloud: point index); "
        "repeatable",
        {},
        0},
       [](BakeSettings& s, const json& v) {
         auto a = to_integers(v);
         s.path_from.insert(s.path_from.end(), a.begin(), a.end());
       },
       [](const BakeSettings& s) { return json(s.path_from); }},
      {{"paths",
        K::integer,
        "Trace AG paths from N query vertices spread over the surface",
        {},
        0,
        100000},
       [](BakeSettings& s, const json& v) { s.paths = v.get<int>(); },
       [](const BakeSettings& s) { return json(s.paths); }},
      {{"offsets",
        K::integer,
        "N offset curves from the source set at max(u) k / (N + 1)",
        {},
        0,
        100000},
       [](BakeSettings& s, const json& v) { s.offsets = v.get<int>(); },
       [](const BakeSettings& s) { return json(s.offsets); }},
      {{"offset-distances",
        K::number_list,
        "Offset curves at these distances (comma-separated)",
        {},
        0},
       [](BakeSettings& s, const json& v) { s.offset_distances = to_numbers(v); },
       [](const BakeSettings& s) { return json(s.offset_distances); }},
      {{"medial-axis",
        K::flag,
        "The geodesic medial axis of the source set (e.g. with --source-boundary)",
        {}},
       [](BakeSettings& s, const json& v) { s.medial_axis = v.get<bool>(); },
       [](const BakeSettings& s) { return json(s.medial_axis); }},
      {{"medial-axis-prune",
        K::number,
        "Prune medial-axis branches shorter than this fraction of the bounding-box diagonal "
        "(default: 3 mean edge lengths, or half the distance at the junction)",
        {},
        0,
        1},
       [](BakeSettings& s, const json& v) { s.medial_axis_prune = v.get<double>(); },
       [](const BakeSettings& s) {
         return s.medial_axis_prune ? json(*s.medial_axis_prune) : json();
       }},
      {{"ridges",
        K::flag,
        "Ridge curves (paper Algorithm 2: seeds found automatically, an f2 map, curves traced "
        "back); meshes only, not point clouds",
        {}},
       [](BakeSettings& s, const json& v) { s.ridges = v.get<bool>(); },
       [](const BakeSettings& s) { return json(s.ridges); }},
      {{"valleys", K::flag, "Valley curves, as --ridges", {}},
       [](BakeSettings& s, const json& v) { s.valleys = v.get<bool>(); },
       [](const BakeSettings& s) { return json(s.valleys); }},
      // Textures (their sizes are recorded only when a texture is baked, so other bakes keep their
      // fingerprints)
      {{"texture",
        K::path,
        "Bake the map in UV space: .exr (32-bit float, raw, -1 or --unreached-value where "
        "unreached), .png (16-bit grey + alpha, normalised over the reached range) or .tif; mesh m "
        "> 0 of several gets PATH with _m before the extension",
        {}},
       [](BakeSettings& s, const json& v) { s.texture = v.get<std::string>(); },
       [](const BakeSettings& s) { return json(s.texture); }},
      {{"texture-size", K::integer, "Texture width and height in texels", {}, 1, 16384},
       [](BakeSettings& s, const json& v) { s.texture_size = v.get<int>(); },
       [](const BakeSettings& s) { return wants_texture(s) ? json(s.texture_size) : json(); }},
      {{"uv-set",
        K::integer,
        "Bake on TEXCOORD_K; without it (or when it overlaps) agmap makes a UV atlas as a new "
        "TEXCOORD set",
        {},
        0,
        1000},
       [](BakeSettings& s, const json& v) { s.uv_set = v.get<int>(); },
       [](const BakeSettings& s) { return wants_texture(s) ? json(s.uv_set) : json(); }},
      {{"padding",
        K::integer,
        "Gutter texels grown around every chart (bilinear filtering and mipmaps)",
        {},
        0,
        1024},
       [](BakeSettings& s, const json& v) { s.padding = v.get<int>(); },
       [](const BakeSettings& s) { return wants_texture(s) ? json(s.padding) : json(); }},
      {{"preview",
        K::path,
        "Write a colour-mapped PNG of the texture (viridis), isolines at the "
        "--isocontours/--levels levels",
        {}},
       [](BakeSettings& s, const json& v) { s.preview = v.get<std::string>(); },
       [](const BakeSettings& s) { return json(s.preview); }},
      {{"embed-texture",
        K::flag,
        "Embed the texture (PNG) in the output glTF, with an unlit preview material on a copy of "
        "the mesh",
        {}},
       [](BakeSettings& s, const json& v) { s.embed_texture = v.get<bool>(); },
       [](const BakeSettings& s) { return s.embed_texture ? json(true) : json(); }},
      {{"direction-attribute",
        K::flag,
        "Add _AG_DIRECTION (VEC3): the characteristic direction at each vertex",
        {}},
       [](BakeSettings& s, const json& v) { s.direction_attribute = v.get<bool>(); },
       [](const BakeSettings& s) { return json(s.direction_attribute); }},
      {{"map-texcoord",
        K::flag,
        "Also write the map as the next free TEXCOORD set (u = distance, v = 1 where reached, else "
        "0), which gltfpack and engines keep where they drop _AG_* attributes",
        {}},
       [](BakeSettings& s, const json& v) { s.map_texcoord = v.get<bool>(); },
       [](const BakeSettings& s) { return s.map_texcoord ? json(true) : json(); }},
      {{"curve-primitive",
        K::choice,
        "How curves are written: line-strip (default: a LINE_STRIP primitive per polyline, one "
        "LINES primitive beyond 32) or lines (one indexed LINES primitive per curve set, which "
        "gltf-transform optimize can join)",
        {"line-strip", "lines"}},
       [](BakeSettings& s, const json& v) { s.curve_lines = v.get<std::string>() == "lines"; },
       [](const BakeSettings& s) { return s.curve_lines ? json("lines") : json(); }},
  };
  return entries;
}

std::string kind_name(OptionKind k) {
  switch (k) {
    case OptionKind::flag:
      return "true or false";
    case OptionKind::integer:
      return "an integer";
    case OptionKind::number:
      return "a number";
    case OptionKind::text:
      return "a string";
    case OptionKind::path:
      return "a path";
    case OptionKind::choice:
      return "a string";
    case OptionKind::integer_list:
      return "an integer or an array of integers";
    case OptionKind::number_list:
      return "an array of numbers";
    case OptionKind::point_list:
      return "an array of [x, y, z] points";
  }
  return "a value";
}

// kind_name, with a number option's words: "a number or nan".
std::string kind_text(const OptionSpec& spec) {
  std::string text = kind_name(spec.kind);
  if (spec.kind == OptionKind::number)
    for (const std::string& word : spec.choices) text += " or " + word;
  return text;
}

std::string number_text(double x) {
  std::ostringstream ss;
  ss << x;
  return ss.str();
}

void check_range(const OptionSpec& spec, double x) {
  if (!std::isfinite(x)) throw Error(std::string(spec.name) + ": must be a finite number");
  if (x < spec.min || x > spec.max) {
    std::string range = spec.max >= 1e300
                            ? "at least " + number_text(spec.min)
                            : "between " + number_text(spec.min) + " and " + number_text(spec.max);
    throw Error(std::string(spec.name) + ": " + number_text(x) + " is out of range (must be " +
                range + ")");
  }
}

// A number option's words (OptionSpec::choices, e.g. "nan" for unreached-value) stand beside its
// numbers.
bool is_number_word(const OptionSpec& spec, const std::string& text) {
  return std::find(spec.choices.begin(), spec.choices.end(), text) != spec.choices.end();
}

// Checks `value` against the spec and returns it in the one shape the setter reads.
json normalise(const OptionSpec& spec, const json& value, const std::string& base_dir) {
  const std::string name = spec.name;
  auto wrong = [&]() {
    return Error(name + ": must be " + kind_text(spec) + ", got " + value.dump());
  };
  switch (spec.kind) {
    case OptionKind::flag:
      if (!value.is_boolean()) throw wrong();
      return value;
    case OptionKind::integer:
      if (!value.is_number_integer()) throw wrong();
      check_range(spec, value.get<double>());
      return value;
    case OptionKind::number:
      if (value.is_string() && is_number_word(spec, value.get<std::string>())) return value;
      if (!value.is_number()) throw wrong();
      check_range(spec, value.get<double>());
      return value;
    case OptionKind::text:
      if (!value.is_string() || value.get<std::string>().empty()) throw wrong();
      return value;
    case OptionKind::path: {
      if (!value.is_string() || value.get<std::string>().empty()) throw wrong();
      std::filesystem::path p(value.get<std::string>());
      if (!base_dir.empty() && p.is_relative()) p = std::filesystem::path(base_dir) / p;
      return p.lexically_normal().string();
    }
    case OptionKind::choice: {
      if (!value.is_string()) throw wrong();
      for (const auto& c : spec.choices)
        if (c == value.get<std::string>()) return value;
      std::string list;
      for (const auto& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
      throw Error(name + ": '" + value.get<std::string>() + "' is not one of " + list);
    }
    case OptionKind::integer_list: {
      json arr = value.is_array() ? value : json::array({value});
      for (const auto& e : arr) {
        if (!e.is_number_integer()) throw wrong();
        check_range(spec, e.get<double>());
      }
      return arr;
    }
    case OptionKind::number_list: {
      json arr = value.is_array() ? value : json::array({value});
      for (const auto& e : arr) {
        if (!e.is_number()) throw wrong();
        check_range(spec, e.get<double>());
      }
      return arr;
    }
    case OptionKind::point_list: {
      json arr =
          value.is_array() && (value.empty() || value[0].is_array()) ? value : json::array({value});
      for (const auto& p : arr) {
        if (!p.is_array() || p.size() != 3) throw wrong();
        for (const auto& c : p)
          if (!c.is_number() || !std::isfinite(c.get<double>())) throw wrong();
      }
      return arr;
    }
  }
  throw wrong();
}

json parse_scalar_text(const OptionSpec& spec, const std::string& text) {
  const std::string name = spec.name;
  auto bad = [&]() { return Error(name + ": '" + text + "' is not " + kind_text(spec)); };
  switch (spec.kind) {
    case OptionKind::integer:
    case OptionKind::integer_list: {
      size_t used = 0;
      long long x = 0;
      try {
        x = std::stoll(text, &used);
      } catch (const std::exception&) {
        throw bad();
      }
      if (used != text.size()) throw bad();
      return x;
    }
    case OptionKind::number:
    case OptionKind::number_list: {
      if (is_number_word(spec, text)) return text;
      size_t used = 0;
      double x = 0;
      try {
        x = std::stod(text, &used);
      } catch (const std::exception&) {
        throw bad();
      }
      if (used != text.size()) throw bad();
      return x;
    }
    case OptionKind::point_list: {
      std::stringstream ss(text);
      double x, y, z;
      char c1 = 0, c2 = 0;
      if (!(ss >> x >> c1 >> y >> c2 >> z) || c1 != ',' || c2 != ',' || !(ss >> std::ws).eof())
        throw Error(name + ": expected X,Y,Z, got '" + text + "'");
      return json::array({x, y, z});
    }
    default:
      return text;
  }
}

}  // namespace

// Declared in texture.h; here so that the option table (and a fuzz build of it) links without
// the texture stage.
bool wants_texture(const BakeSettings& s) {
  return !s.texture.empty() || !s.preview.empty() || s.embed_texture;
}

const std::vector<OptionSpec>& bake_options() {
  static const std::vector<OptionSpec> specs = [] {
    std::vector<OptionSpec> out;
    for (const auto& e : table()) out.push_back(e.spec);
    return out;
  }();
  return specs;
}

const OptionSpec* find_bake_option(const std::string& name) {
  for (const auto& spec : bake_options())
    if (name == spec.name) return &spec;
  return nullptr;
}

json option_defaults();  // below, beside the schema that shows them too

json option_default(const OptionSpec& spec) {
  static const json defaults = option_defaults();
  const auto it = defaults.find(spec.name);
  return it == defaults.end() || it->is_boolean() ? json() : *it;
}

void apply_option(BakeSettings& settings, const OptionSpec& spec, const json& value,
                  const std::string& base_dir) {
  for (const auto& e : table()) {
    if (std::string(e.spec.name) != spec.name) continue;
    const json v = normalise(e.spec, value, base_dir);
    try {
      e.set(settings, v);
    } catch (const json::exception&) {
      throw Error(std::string(spec.name) + ": must be " + kind_text(spec) + ", got " +
                  value.dump());
    }
    return;
  }
  throw Error(std::string(spec.name) + ": unknown option");
}

json option_value_from_text(const OptionSpec& spec, const std::vector<std::string>& occurrences) {
  switch (spec.kind) {
    case OptionKind::flag:
      return !occurrences.empty();
    case OptionKind::integer_list:
    case OptionKind::point_list: {
      json arr = json::array();
      for (const auto& t : occurrences) arr.push_back(parse_scalar_text(spec, t));
      return arr;
    }
    case OptionKind::number_list: {
      json arr = json::array();
      for (const auto& t : occurrences) {
        std::stringstream ss(t);
        std::string item;
        while (std::getline(ss, item, ',')) arr.push_back(parse_scalar_text(spec, item));
      }
      return arr;
    }
    default:
      return parse_scalar_text(spec, occurrences.back());
  }
}

json settings_to_json(const BakeSettings& settings) {
  json out = json::object();
  out["input"] = settings.input;
  out["output"] = settings.output;
  for (const auto& e : table()) {
    json v = e.get(settings);
    if (v.is_null() || (v.is_string() && v.get<std::string>().empty())) continue;  // unset
    out[e.spec.name] = v;
  }
  return out;
}

json portable_settings(const BakeSettings& settings) {
  json s = settings_to_json(settings);
  s.erase("output");
  s["input"] = std::filesystem::path(settings.input).filename().string();
  for (const OptionSpec& spec : bake_options())
    if (spec.kind == OptionKind::path) s.erase(spec.name);
  return s;
}

// What a bake does when an option is left out, as the schema's "default" of each option that has
// one: read off a default BakeSettings (with a texture, so that the texture options answer),
// and the curvature speeds' anisotropy ratio. Paths and sources have none.
json option_defaults() {
  BakeSettings d;
  d.texture = "texture.png";
  json out = settings_to_json(d);
  out.erase("texture");
  for (const OptionSpec& spec : bake_options()) {
    if (spec.kind == OptionKind::flag && !out.contains(spec.name))
      out[spec.name] = false;  // recorded only when set
    if (spec.kind == OptionKind::path || spec.kind == OptionKind::text ||
        spec.kind == OptionKind::integer_list || spec.kind == OptionKind::point_list ||
        spec.kind == OptionKind::number_list)
      out.erase(spec.name);
  }
  out["anisotropy"] = CurvatureSpeedOptions{}.default_anisotropy;
  out["unreached-value"] = kDefaultUnreachedValue;  // settings JSON leaves the default out
  return out;
}

json manifest_schema() {
  const json defaults = option_defaults();
  json props = json::object();
  for (const auto& spec : bake_options()) {
    json p;
    p["description"] = spec.help;
    if (defaults.contains(spec.name)) p["default"] = defaults[spec.name];
    auto bounded = [&](json t) {
      if (spec.min > -1e300) t["minimum"] = spec.min;
      if (spec.max < 1e300) t["maximum"] = spec.max;
      return t;
    };
    switch (spec.kind) {
      case OptionKind::flag:
        p["type"] = "boolean";
        break;
      case OptionKind::integer:
        p.update(bounded({{"type", "integer"}}));
        break;
      case OptionKind::number:
        if (spec.choices.empty())
          p.update(bounded({{"type", "number"}}));
        else
          p["oneOf"] = json::array({bounded({{"type", "number"}}), {{"enum", spec.choices}}});
        break;
      case OptionKind::text:
      case OptionKind::path:
        p["type"] = "string";
        p["minLength"] = 1;
        break;
      case OptionKind::choice:
        p["enum"] = spec.choices;
        break;
      case OptionKind::integer_list:
        p["oneOf"] = json::array({bounded({{"type", "integer"}}),
                                  {{"type", "array"}, {"items", bounded({{"type", "integer"}})}}});
        break;
      case OptionKind::number_list:
        p["type"] = "array";
        p["items"] = bounded({{"type", "number"}});
        break;
      case OptionKind::point_list: {
        json point = {
            {"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 3}, {"maxItems", 3}};
        p["oneOf"] = json::array({point, {{"type", "array"}, {"items", point}}});
        break;
      }
    }
    props[spec.name] = p;
  }
  json job_props = props;
  job_props["input"] = {{"type", "string"},
                        {"minLength", 1},
                        {"description", "Input asset, relative to the manifest's folder"}};
  job_props["output"] = {
      {"type", "string"},
      {"minLength", 1},
      {"description", "Output .glb or .gltf, relative to the manifest's folder"}};
  json schema;
  schema["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  schema["title"] = "agmap batch manifest";
  schema["type"] = "object";
  schema["additionalProperties"] = false;
  schema["required"] = {"jobs"};
  schema["properties"]["defaults"] = {
      {"type", "object"}, {"additionalProperties", false}, {"properties", props}};
  schema["properties"]["jobs"] = {{"type", "array"},
                                  {"items",
                                   {{"type", "object"},
                                    {"additionalProperties", false},
                                    {"required", {"input", "output"}},
                                    {"properties", job_props}}}};
  return schema;
}

}  // namespace agmap
