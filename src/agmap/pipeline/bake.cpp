// The one bake: load every input kind into parts -> resolve sources once -> bake each part
// (part.h: speed, solve, curves, attributes, report entry) -> write each output format. A part is
// a mesh or a cloud; where its values go back to (a glTF or OBJ mesh, the POINTS primitives of a
// glTF cloud, a PLY file) is its Origin.
#include "agmap/pipeline/bake.h"

#include <Eigen/LU>
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include "agmap/error.h"
#include "agmap/extract/sources.h"
#include "agmap/io/asset.h"
#include "agmap/io/point_cloud.h"
#include "agmap/mesh/weld.h"
#include "agmap/pipeline/bake_points.h"
#include "agmap/pipeline/cloud_curves.h"
#include "agmap/pipeline/curves.h"
#include "agmap/pipeline/gltf_clouds.h"
#include "agmap/pipeline/outputs.h"
#include "agmap/pipeline/part.h"
#include "agmap/pipeline/parts.h"
#include "agmap/pipeline/report.h"
#include "agmap/pipeline/sources.h"
#include "agmap/pipeline/texture.h"

namespace agmap {
namespace {

// The header of a PLY file up to end_header ("" when unreadable).
std::string ply_text_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string header, line;
  while (std::getline(in, line) && header.size() < 65536) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    header += line + "\n";
    if (line == "end_header") break;
  }
  return header;
}

// A PLY with a non-empty face element is a mesh (unless --as-points); known from its header, so
// the settings are checked before the file is read.
bool ply_has_faces(const std::string& path) {
  std::istringstream header(ply_text_header(path));
  std::string line;
  while (std::getline(header, line)) {
    std::istringstream words(line);
    std::string keyword, name, count;
    words >> keyword >> name >> count;
    if (keyword == "element" && name == "face") return !count.empty() && count != "0";
  }
  return false;
}

// The checks every bake makes before it reads anything (extensions in any case).
void check_settings(const BakeSettings& s) {
  if (s.input.empty()) throw Error("bake: no input file given");
  if (s.output.empty()) throw Error(s.input + ": no output file given (-o OUTPUT)");
  const std::string out = lower_extension(s.output);
  if (is_ply_path(s.input)) {
    if (out != ".ply") throw Error(s.output + ": the output of a PLY input must end in .ply");
  } else if (out != ".glb" && out != ".gltf") {
    throw Error(s.output + ": the output must end in .glb or .gltf");
  }
  if (std::filesystem::exists(s.input) && std::filesystem::exists(s.output) &&
      std::filesystem::equivalent(s.input, s.output))
    throw Error(s.output + ": the output would overwrite the input");
  if (!(s.sigma > 0)) throw Error(s.input + ": --sigma must be positive");
  if (s.neighbors < 3) throw Error(s.input + ": --neighbors must be at least 3");
  // Before the load (seconds on a large mesh), and in the same words as sources.cpp's check of
  // what the given options found; a missing input is the loader's to name.
  if (s.source_vertex.empty() && s.source_point.empty() && !s.source_boundary &&
      s.source_attribute.empty() && !s.source_per_part && std::filesystem::exists(s.input))
    throw Error(s.input +
                ": no source vertex: give --source-vertex, --source-point, --source-boundary, "
                "--source-attribute or --source-per-part");
}

// What a bake whose every part is a cloud (a PLY, --as-points, a points-only glTF) cannot do.
void check_cloud_settings(const BakeSettings& s) {
  if (s.solver == SolverKind::ts)
    throw Error(s.input + ": --solver ts needs triangles; a point cloud has none");
  check_cloud_curves(s);
  if (!s.texture.empty() || !s.preview.empty() || s.embed_texture)
    throw Error(s.input + ": textures need a mesh with UVs, not a point cloud");
}

// What a bake of a PLY mesh cannot do: its output is a PLY too, which holds no UVs, textures or
// polylines.
void check_ply_mesh_settings(const BakeSettings& s) {
  if (!s.texture.empty() || !s.preview.empty() || s.embed_texture)
    throw Error(s.input + ": textures need a mesh with UVs; a PLY mesh has none");
  if (wants_curves(s) && s.curves_json.empty())
    throw Error(s.output +
                ": a PLY output holds only the mesh: add --curves-json PATH to get the curves");
}

// Where a part's values go back to.
struct Origin {
  int mesh = -1;   // asset.meshes index
  int cloud = -1;  // index into Input::clouds
};

// Every input kind as parts, with what the writers need to put the values back.
struct Input {
  std::optional<Asset> asset;  // glTF or OBJ
  std::optional<PlyAsset> ply;
  std::vector<int> ply_welded;    // a PLY mesh: its vertex -> welded row (-1: no face uses it)
  std::vector<GltfCloud> clouds;  // the glTF's POINTS primitives (gltf_clouds.h)
  std::vector<Part> parts;        // the meshes (asset.meshes order), then the clouds; a PLY: one
  std::vector<Origin> origins;    // one per part
  std::vector<PartIdentity> identity;  // one per part: the report entry's name and numbering
  const char* input_kind = nullptr;    // the report's "input_kind" (none for meshes)
  bool all_clouds = false;
};

Input load_input(const BakeSettings& settings) {
  Input in;
  if (is_ply_path(settings.input)) {
    in.ply = load_ply(settings.input);
    in.input_kind = "ply";
    if (in.ply->triangles.rows() > 0 && !settings.as_points) {
      // A PLY mesh, welded as glTF and OBJ meshes are (its faces then go back out as they came).
      WeldOptions weld;
      weld.relative_tolerance = settings.weld_tolerance;
      WeldResult w = weld_vertices(in.ply->cloud.P, in.ply->triangles, weld);
      Part p;
      p.kind = PartKind::mesh;
      p.name = std::filesystem::path(settings.input).stem().string();
      p.label = "mesh '" + p.name + "'";
      p.context = settings.input;
      p.surface = std::move(w.surface);
      in.ply_welded = std::move(w.welded_of_input);
      PartIdentity& id = in.identity.emplace_back();
      id.name = p.name;
      id.vertices = in.ply->cloud.P.rows();
      id.welded_vertices = p.surface.V.rows();
      id.triangles = p.surface.F.rows();
      in.parts.push_back(std::move(p));
      in.origins.push_back({});
      return in;
    }
    in.all_clouds = true;
    Part p;
    p.kind = PartKind::cloud;
    p.name = std::filesystem::path(settings.input).stem().string();
    p.label = "cloud '" + p.name + "'";
    p.context = settings.input;
    p.surface.V = in.ply->cloud.P;
    p.N = in.ply->cloud.N;
    PartIdentity& id = in.identity.emplace_back();
    id.name = p.name;
    id.vertices = id.welded_vertices = p.surface.V.rows();
    in.parts.push_back(std::move(p));
    in.origins.push_back({});
    return in;
  }
  LoadOptions load_options;
  load_options.weld_tolerance = settings.weld_tolerance;
  in.asset = load_asset(settings.input, load_options);
  const Asset& asset = *in.asset;
  if (settings.as_points)
    in.input_kind = "mesh vertices";
  else if (asset.meshes.empty() && !asset.point_primitives.empty())
    in.input_kind = "gltf points";
  in.all_clouds = settings.as_points || (asset.meshes.empty() && !asset.point_primitives.empty());
  for (size_t m = 0; m < asset.meshes.size(); ++m) {
    const MeshSurface& mesh = asset.meshes[m];
    Part p;
    p.kind = settings.as_points ? PartKind::cloud : PartKind::mesh;
    p.name = mesh.name;
    p.label = "mesh '" + mesh.name + "'";
    p.context = settings.as_points ? settings.input + " (" + mesh.name + ")" : settings.input;
    p.surface.V = mesh.surface.V;
    if (!settings.as_points) p.surface.F = mesh.surface.F;
    PartIdentity& id = in.identity.emplace_back();
    id.name = mesh.name;
    id.mesh = mesh.mesh;
    id.vertices = mesh.stats.input_vertices;
    id.welded_vertices = mesh.stats.welded_vertices;
    id.triangles = p.surface.F.rows();  // 0 with --as-points: solved as a cloud
    in.parts.push_back(std::move(p));
    in.origins.push_back({static_cast<int>(m), -1});
  }
  // POINTS primitives are clouds of their own: no neighbourhood joins a cloud to a mesh, and a
  // source reaches only the surface it is on.
  if (!asset.point_primitives.empty())
    in.clouds = gltf_clouds(asset, settings.point_clouds, settings.input);
  const auto& prims = asset.point_primitives;
  for (size_t c = 0; c < in.clouds.size(); ++c) {
    const GltfCloud& cloud = in.clouds[c];
    Part p;
    p.kind = PartKind::cloud;
    p.name = cloud.name;
    p.label = "cloud '" + cloud.name + "'";
    p.context = settings.input + " (" + cloud.name + ")";
    p.surface.V = cloud.P;
    p.N = cloud.N;
    PartIdentity& id = in.identity.emplace_back();
    id.name = cloud.name;
    id.cloud = static_cast<int>(c);
    id.world = cloud.world;
    id.mesh = prims[cloud.members.front()].mesh;
    id.vertices = id.welded_vertices = cloud.P.rows();
    for (int k : cloud.members) id.primitives.emplace_back(prims[k].mesh, prims[k].primitive);
    in.parts.push_back(std::move(p));
    in.origins.push_back({-1, static_cast<int>(c)});
  }
  return in;
}

// Sources and --path-from queries, as rows of each part.
struct PartSources {
  std::vector<std::vector<int>> sources, path_queries;
};

PartSources resolve_part_sources(const BakeSettings& settings, const Input& in) {
  PartSources out;
  const bool points_only = in.asset && in.asset->meshes.empty() && !in.clouds.empty();
  const bool ply_mesh = in.ply && !in.ply_welded.empty();
  if (((in.ply && !ply_mesh) || points_only) && settings.source_boundary)
    throw Error(settings.input + ": --source-boundary: a point cloud has no boundary");
  if (in.ply) {
    const int np = static_cast<int>(in.ply->cloud.P.rows());
    const Surface& rows = in.parts[0].surface;  // a mesh's welded vertices, or the points
    if (!settings.source_attribute.empty())
      throw Error(
          settings.input +
          ": --source-attribute is not read from PLY files; use --source-vertex or --source-point");
    // A point number of --source-vertex or --path-from, checked against the file, as a row.
    auto point_number = [&](const char* flag, long long i) {
      if (i < 0 || i >= np)
        throw Error(settings.input + ": " + flag + " " + std::to_string(i) +
                    " is out of range (the " + (ply_mesh ? "mesh has " : "cloud has ") +
                    std::to_string(np) + (ply_mesh ? " vertices" : " points") +
                    ", numbered from 0)");
      if (!ply_mesh) return static_cast<int>(i);
      const int row = in.ply_welded[static_cast<size_t>(i)];
      if (row < 0)
        throw Error(settings.input + ": " + flag + " " + std::to_string(i) +
                    ": the vertex is on no face");
      return row;
    };
    std::vector<int> sources, queries;
    for (long long i : settings.source_vertex)
      sources.push_back(point_number("--source-vertex", i));
    for (const Eigen::Vector3d& p : settings.source_point) {
      Eigen::Index best = 0;
      (rows.V.rowwise() - p.transpose()).rowwise().squaredNorm().minCoeff(&best);
      sources.push_back(static_cast<int>(best));
    }
    if (settings.source_boundary) {
      const std::vector<int> b = boundary_vertices(rows);
      if (b.empty())
        throw Error(settings.input +
                    ": --source-boundary: the surface is closed (it has no boundary vertices)");
      sources.insert(sources.end(), b.begin(), b.end());
    }
    if (ply_mesh && settings.source_per_part) {
      std::optional<Eigen::Vector3d> point;
      if (!settings.source_point.empty()) point = settings.source_point.front();
      add_part_sources(mesh_parts(rows.F, static_cast<int>(rows.V.rows())), rows.V, point, sources);
    }
    if (sources.empty() && !settings.source_per_part)
      throw Error(settings.input +
                  ": no source given (--source-vertex, --source-point or --source-per-part)");
    for (long long i : settings.path_from) queries.push_back(point_number("--path-from", i));
    out.sources = {sources};
    out.path_queries = {queries};
    return out;
  }
  const Asset& asset = *in.asset;
  const SourceSets sets =
      resolve_sources(asset, settings, in.clouds.empty() ? nullptr : &in.clouds);
  const PathQueries queries = resolve_path_queries(asset, settings, sets, in.clouds);
  for (const Origin& o : in.origins) {
    out.sources.push_back(o.mesh >= 0 ? sets.per_mesh[o.mesh] : sets.per_cloud[o.cloud]);
    out.path_queries.push_back(o.mesh >= 0 ? queries.per_mesh[o.mesh] : queries.per_cloud[o.cloud]);
  }
  return out;
}

// The curves of a glTF cloud: line nodes in the cloud's frame (world clouds' curves are roots of
// the scene, mesh-local ones children of the mesh's nodes) and --curves-json entries naming the
// cloud, its coordinates and primitives, with "source" and "start" in the input numbering
// (triangle vertices, then points) as --source-vertex and --path-from take them.
void collect_cloud_curves(const Asset& asset, const GltfCloud& cloud, int c,
                          const std::vector<Curve>& curves, std::vector<PointCurves>& nodes,
                          nlohmann::json& doc) {
  const auto& prims = asset.point_primitives;
  PointCurves pc;
  pc.mesh = cloud.world ? -1 : prims[cloud.members.front()].mesh;
  pc.node_extras = {{"agmap", {{"cloud", c}, {"cloud_name", cloud.name}}}};
  nlohmann::json own = {{"curves", nlohmann::json::array()}};
  collect_curves(curves, -1, cloud.name, pc.curves, own);
  nlohmann::json primitives = nlohmann::json::array();
  for (int p : cloud.members)
    primitives.push_back({{"mesh", prims[p].mesh}, {"primitive", prims[p].primitive}});
  auto input_number = [&](int row) {
    size_t k = 0;
    while (k + 1 < cloud.members.size() && cloud.first_row[k + 1] <= row) ++k;
    return static_cast<long long>(asset.input_vertex_count) + prims[cloud.members[k]].first_point +
           row - cloud.first_row[k];
  };
  for (nlohmann::json& j : own["curves"]) {
    for (const char* key : {"source", "start"})
      if (j.contains(key)) j[key] = input_number(j[key].get<int>());
    j.erase("mesh");
    j.erase("mesh_name");
    j["cloud"] = c;
    j["cloud_name"] = cloud.name;
    j["coordinates"] = cloud.world ? "world" : "mesh-local";
    j["primitives"] = primitives;
    doc["curves"].push_back(std::move(j));
  }
  nodes.push_back(std::move(pc));
}

// The rows of one POINTS primitive of a cloud, directions turned back into the primitive's own
// frame (a direction d in the world is A d_local).
PointOutputs primitive_outputs(const Asset& asset, const GltfCloud& cloud, size_t member,
                               const std::vector<VertexAttribute>& attributes) {
  const int p = cloud.members[member];
  const PointPrimitive& pp = asset.point_primitives[p];
  const size_t r0 = cloud.first_row[member], np = static_cast<size_t>(pp.positions.rows());
  const bool moved = cloud.world && pp.instances > 0;
  const Eigen::Matrix3d back = moved ? Eigen::Matrix3d(pp.world.topLeftCorner<3, 3>().inverse())
                                     : Eigen::Matrix3d::Identity();
  PointOutputs po;
  po.point_primitive = p;
  for (const VertexAttribute& a : attributes) {
    VertexAttribute slice{a.name, a.components, a.unsigned_byte, {}};
    const size_t nc = a.components;
    slice.values.assign(a.values.begin() + r0 * nc, a.values.begin() + (r0 + np) * nc);
    if (nc == 3 && !a.unsigned_byte)  // _AG_DIRECTION, _AG_KDIR_MAX
      for (size_t i = 0; i < np; ++i) {
        Eigen::Vector3d d = back * Eigen::Vector3d(slice.values[3 * i], slice.values[3 * i + 1],
                                                   slice.values[3 * i + 2]);
        if (moved && d.norm() > 0) d.normalize();
        for (int k = 0; k < 3; ++k) slice.values[3 * i + k] = d[k];
      }
    po.attributes.push_back(std::move(slice));
  }
  return po;
}

// The file's values per vertex: a cloud's rows are its points; a PLY mesh's vertex i is welded
// row welded[i] (-1: on no face, unreached).
std::vector<double> ply_distance(const PartBake& baked, const std::vector<int>& welded) {
  if (welded.empty()) return baked.distance;
  std::vector<double> u(welded.size(), std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < welded.size(); ++i)
    if (welded[i] >= 0) u[i] = baked.distance[welded[i]];
  return u;
}

void write_ply_output(const BakeSettings& settings, const PlyAsset& ply, const PartBake& baked,
                      const std::vector<int>& welded, OutputFiles& files) {
  const std::vector<double> u = ply_distance(baked, welded);
  std::vector<PlyProperty> props;
  props.push_back({"ag_distance", u});
  // ASCII PLY has no NaN that readers agree on (CGAL's, and so agmap's own, refuses "nan"): an
  // ASCII output stores -1 for unreached points even with --unreached-value nan; ag_reached = 0
  // marks them either way.
  const double unreached =
      std::isfinite(settings.unreached_value) || ply.binary ? settings.unreached_value : -1.0;
  for (double& x : props.back().values)
    if (!std::isfinite(x)) x = unreached;
  std::vector<double> reached(u.size());
  for (size_t i = 0; i < u.size(); ++i) reached[i] = std::isfinite(u[i]) ? 1.0 : 0.0;
  props.push_back({"ag_reached", reached});
  // MeshLab shows a vertex `quality` without set-up (issue 15); ag_distance stays the contract.
  // An input that has its own quality keeps it.
  if (ply_text_header(settings.input).find(" quality\n") == std::string::npos)
    props.push_back({"quality", props.front().values});
  const Eigen::Index np = static_cast<Eigen::Index>(u.size());
  auto column = [&](const RowMatrixX3d& m, int c) {
    std::vector<double> v(np, 0.0);
    for (Eigen::Index i = 0; i < np; ++i) {
      const Eigen::Index row = welded.empty() ? i : welded[i];
      if (row >= 0) v[i] = m(row, c);
    }
    return v;
  };
  if (baked.curvature.rows() > 0) {
    props.push_back({"ag_kmin", column(baked.curvature, 0)});
    props.push_back({"ag_kmax", column(baked.curvature, 1)});
  }
  if (baked.direction.rows() > 0)
    for (int d = 0; d < 3; ++d)
      props.push_back({std::string("ag_direction_") + "xyz"[d], column(baked.direction, d)});
  files.write_with(settings.output, [&](const std::string& path) { write_ply(ply, props, path); });
}

}  // namespace

BakeResult bake(const BakeSettings& settings, const ProgressCallback& progress) {
  auto say = [&](const std::string& stage, double f) {
    if (progress) progress(stage, f);
  };
  check_settings(settings);
  const bool ply = is_ply_path(settings.input);
  if (ply && !settings.as_points && ply_has_faces(settings.input))
    check_ply_mesh_settings(settings);
  else if (settings.as_points || ply)
    check_cloud_settings(settings);
  else
    check_texture_settings(settings);
  const auto t_total = Clock::now();
  BakeResult result;
  BakeReport report;

  say("load", 0.0);
  auto t = Clock::now();
  const Input in = load_input(settings);
  report.load_seconds = seconds_since(t);
  report.input_kind = in.input_kind;
  if (in.all_clouds) check_cloud_settings(settings);
  const PartSources sources = resolve_part_sources(settings, in);

  // Each part once, meshes and clouds alike.
  const size_t n = in.parts.size();
  std::vector<PartBake> baked(n);
  std::vector<Coverage> coverage;
  int two_sheets = 0, sheet_points = 0;
  double sheet_h = 0;
  bool any_cloud = false, skipped_features = false;
  for (size_t i = 0; i < n; ++i) {
    const Part& part = in.parts[i];
    baked[i] = bake_part(settings, part, sources.sources[i], sources.path_queries[i], progress,
                         0.1 + 0.8 * i / n, 0.1 + 0.8 * (i + 1) / n);
    const PartBake& b = baked[i];
    report.seconds += b.seconds;
    coverage.push_back(b.report.coverage);
    report.parts.push_back(b.report);
    report.parts.back().identity = in.identity[i];
    if (part.kind != PartKind::cloud) continue;
    any_cloud = true;
    if (!b.solved) continue;
    two_sheets += b.two_sheet_points;
    sheet_points += static_cast<int>(part.surface.V.rows());
    sheet_h = std::max(sheet_h, b.h_max);
    skipped_features = skipped_features || settings.ridges || settings.valleys;
  }
  if (any_cloud) {
    warn_two_sheets(settings.input, two_sheets, sheet_points, sheet_h);  // one line for all clouds
    report.two_sheet_points = two_sheets;
  }
  if (skipped_features)
    std::fprintf(stderr,
                 "agmap: warning: %s: --ridges and --valleys are made on the meshes only, not on "
                 "POINTS clouds\n",
                 settings.input.c_str());
  warn_unreached(settings.input, coverage, report.warnings);

  say("write", 0.9);
  t = Clock::now();
  OutputFiles files;  // removes what it wrote unless committed
  nlohmann::json curves_doc = {{"curves", nlohmann::json::array()}};
  if (in.ply) {
    std::vector<CurveSet>
        unused;  // a PLY holds no polylines: --curves-json only (check_cloud_curves)
    collect_curves(baked[0].curves, 0, in.parts[0].name, unused, curves_doc);
    if (!settings.dump_values.empty())
      files.write_text(settings.dump_values, dump_values_text(ply_distance(baked[0], in.ply_welded),
                                                              settings.unreached_value));
    if (!settings.curves_json.empty())
      files.write_text(settings.curves_json, curves_doc.dump(1) + "\n");
    write_ply_output(settings, *in.ply, baked[0], in.ply_welded, files);
  } else {
    const Asset& asset = *in.asset;
    AssetOutputs outputs;
    outputs.meshes.resize(asset.meshes.size());
    std::vector<std::vector<double>> distances(asset.meshes.size());
    const auto& prims = asset.point_primitives;
    std::vector<PointOutputs>& point_outputs = outputs.points;
    point_outputs.resize(prims.size());
    for (size_t p = 0; p < prims.size(); ++p)
      point_outputs[p].point_primitive = static_cast<int>(p);
    for (size_t i = 0; i < n; ++i) {
      const Origin& o = in.origins[i];
      const std::vector<VertexAttribute> attributes = part_attributes(baked[i]);
      if (o.mesh >= 0) {
        distances[o.mesh] = baked[i].distance;
        outputs.meshes[o.mesh].attributes = attributes;
        collect_curves(baked[i].curves, o.mesh, in.parts[i].name, outputs.meshes[o.mesh].curves,
                       curves_doc);
        continue;
      }
      const GltfCloud& cloud = in.clouds[o.cloud];
      for (size_t k = 0; k < cloud.members.size(); ++k)
        point_outputs[cloud.members[k]] = primitive_outputs(asset, cloud, k, attributes);
      if (baked[i].solved && wants_curves(settings))
        collect_cloud_curves(asset, cloud, o.cloud, baked[i].curves, outputs.point_curves,
                             curves_doc);
    }
    if (!settings.dump_values.empty()) {
      // Triangle vertices, then points: the input numbering.
      std::vector<double> points;
      for (const PointOutputs& po : point_outputs)
        points.insert(points.end(), po.attributes[0].values.begin(), po.attributes[0].values.end());
      files.write_text(settings.dump_values,
                       dump_values_text(asset, distances, settings.unreached_value) +
                           dump_values_text(points, settings.unreached_value));
    }
    if (!settings.curves_json.empty())
      files.write_text(settings.curves_json, curves_doc.dump(1) + "\n");
    WriteOptions write_options;
    set_provenance(write_options, settings);
    if (wants_texture(settings)) {
      say("texture", 0.9);
      const auto t_texture = Clock::now();
      report.textures = bake_textures(settings, asset, distances, outputs, write_options, files);
      report.texture_seconds = seconds_since(t_texture);
    }
    files.write_with(settings.output, [&](const std::string& path) {
      write_asset(asset, outputs, path, write_options);
    });
  }
  report.write_seconds = seconds_since(t);
  report.total_seconds = seconds_since(t_total);
  result.report = report_json(settings, report);
  result.written = finish_report(result.report, settings, files);
  say("done", 1.0);
  return result;
}

}  // namespace agmap
