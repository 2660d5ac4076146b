#include "agmap/pipeline/options.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <set>

#include "agmap/error.h"
#include "support/paths.h"
#include "support/run.h"

using namespace agmap;
using json = nlohmann::json;

TEST_CASE("bake_options: every option name is unique and documented") {
  std::set<std::string> names;
  for (const auto& spec : bake_options()) {
    CHECK(names.insert(spec.name).second);
    CHECK(std::string(spec.help).size() > 10);
    CHECK(find_bake_option(spec.name) == &spec);
  }
  for (const char* contract : {"source-vertex", "source-point", "metric", "frame-axis", "solver",
                               "sigma", "neighbors", "dump-values", "report", "B", "anisotropy"})
    CHECK(names.count(contract) == 1);
}

TEST_CASE("apply_option: values, types and ranges") {
  BakeSettings s;
  apply_option(s, *find_bake_option("sigma"), 2.5);
  CHECK(s.sigma == 2.5);
  apply_option(s, *find_bake_option("source-vertex"), json::array({3, 5}));
  apply_option(s, *find_bake_option("source-vertex"), 7);
  CHECK(s.source_vertex == std::vector<long long>{3, 5, 7});
  apply_option(s, *find_bake_option("metric"), "l1");
  CHECK(s.metric == Metric::l1);
  apply_option(s, *find_bake_option("frame-axis"), "z");
  CHECK(s.frame_axis == 2);
  apply_option(s, *find_bake_option("source-point"), json::array({1.0, 2.0, 3.0}));
  REQUIRE(s.source_point.size() == 1);
  CHECK(s.source_point[0].z() == 3.0);
  apply_option(s, *find_bake_option("report"), "out/r.json", "/base");
  CHECK(s.report == "/base/out/r.json");

  CHECK_THROWS_WITH(apply_option(s, *find_bake_option("sigma"), -1.0),
                    Catch::Contains("sigma") && Catch::Contains("range"));
  CHECK_THROWS_WITH(apply_option(s, *find_bake_option("sigma"), "4"),
                    Catch::Contains("must be a number"));
  CHECK_THROWS_WITH(apply_option(s, *find_bake_option("neighbors"), 4.5),
                    Catch::Contains("integer"));
  CHECK_THROWS_WITH(apply_option(s, *find_bake_option("metric"), "spherical"),
                    Catch::Contains("not one of"));
  CHECK_THROWS_WITH(apply_option(s, *find_bake_option("source-point"), json::array({1, 2})),
                    Catch::Contains("source-point"));
  CHECK_THROWS_AS(apply_option(s, *find_bake_option("global-h"), 1), Error);
}

TEST_CASE("option_value_from_text: the command line's text becomes the manifest's JSON") {
  CHECK(option_value_from_text(*find_bake_option("source-vertex"), {"1", "2"}) ==
        json::array({1, 2}));
  CHECK(option_value_from_text(*find_bake_option("sigma"), {"3", "2.5"}) == json(2.5));
  CHECK(option_value_from_text(*find_bake_option("source-point"), {"1,2,3"}) ==
        json::array({json::array({1.0, 2.0, 3.0})}));
  CHECK_THROWS_AS(option_value_from_text(*find_bake_option("source-vertex"), {"1x"}), Error);
  CHECK_THROWS_AS(option_value_from_text(*find_bake_option("sigma"), {"abc"}), Error);
}

TEST_CASE("unreached-value: -1 by default and unrecorded, nan as a word, numbers as given") {
  const OptionSpec& spec = *find_bake_option("unreached-value");
  BakeSettings s;
  CHECK(s.unreached_value == -1.0);
  CHECK_FALSE(
      settings_to_json(s).contains("unreached-value"));  // default bakes keep their fingerprints
  apply_option(s, spec, option_value_from_text(spec, {"nan"}));
  CHECK(std::isnan(s.unreached_value));
  CHECK(settings_to_json(s)["unreached-value"] == "nan");
  BakeSettings back;
  apply_option(back, spec, settings_to_json(s)["unreached-value"]);  // a manifest's "nan"
  CHECK(std::isnan(back.unreached_value));
  apply_option(s, spec, option_value_from_text(spec, {"-2.5"}));
  CHECK(s.unreached_value == -2.5);
  CHECK(settings_to_json(s)["unreached-value"] == -2.5);
  apply_option(s, spec, -1.0);
  CHECK_FALSE(settings_to_json(s).contains("unreached-value"));
  CHECK_THROWS_WITH(apply_option(s, spec, "none"), Catch::Contains("a number or nan"));
  CHECK_THROWS_WITH(apply_option(s, spec, option_value_from_text(spec, {"inf"})),
                    Catch::Contains("finite"));
}

TEST_CASE("settings_to_json: round trip through apply_option") {
  BakeSettings s;
  s.input = "in.glb";
  s.output = "out.glb";
  s.source_vertex = {4, 9};
  s.metric = Metric::euclidean;
  s.sigma = 3;
  s.B = 0.5;
  const json j = settings_to_json(s);
  BakeSettings t;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() == "input" || it.key() == "output") continue;
    apply_option(t, *find_bake_option(it.key()), it.value());
  }
  json a = j, b = settings_to_json(t);
  for (json* x : {&a, &b}) {
    x->erase("input");
    x->erase("output");
  }
  CHECK(a == b);
  CHECK(t.source_vertex == s.source_vertex);
  CHECK(t.sigma == 3);
  CHECK(t.B.value() == 0.5);
  CHECK(t.metric == Metric::euclidean);
}

TEST_CASE("manifest_schema: names every option and requires jobs") {
  const json schema = manifest_schema();
  CHECK(schema["required"] == json::array({"jobs"}));
  for (const auto& spec : bake_options()) {
    CHECK(schema["properties"]["defaults"]["properties"].contains(spec.name));
    CHECK(schema["properties"]["jobs"]["items"]["properties"].contains(spec.name));
  }
}

TEST_CASE("manifest_schema: docs/batch-manifest.schema.json is the table's schema") {
  // Regenerate with: build/agmap manifest-schema > docs/batch-manifest.schema.json
  const json in_repo = json::parse(
      agmap::test::read_text(agmap::test::source_dir("docs/batch-manifest.schema.json")));
  CHECK(in_repo == manifest_schema());
}

TEST_CASE("manifest_schema: defaults are what a bake without the option does") {
  // The Blender addon takes its ranges and defaults from here (issue 19), so they must be the
  // settings' own: a default BakeSettings, the curvature speeds' default anisotropy ratio (4).
  const json props = manifest_schema()["properties"]["defaults"]["properties"];
  const BakeSettings d;
  CHECK(props["texture-size"]["default"] == d.texture_size);
  CHECK(props["padding"]["default"] == d.padding);
  CHECK(props["isocontours"]["default"] == 0);
  CHECK(props["metric"]["default"] == "curvature");
  CHECK(props["sigma"]["default"] == d.sigma);
  CHECK(props["anisotropy"]["default"] == 4.0);
  CHECK(props["anisotropy"]["maximum"] == 1000.0);
  for (const auto& spec : bake_options()) {
    if (spec.kind == OptionKind::flag) CHECK(props[spec.name]["default"] == false);
    if (spec.kind == OptionKind::path || spec.kind == OptionKind::integer_list)
      CHECK_FALSE(props[spec.name].contains("default"));
  }
  // A default is inside its own range.
  for (const auto& [name, p] : props.items())
    if (p.contains("default") && p["default"].is_number() && p.contains("minimum"))
      CHECK(p["default"].get<double>() >= p["minimum"].get<double>());
}
