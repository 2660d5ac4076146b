// The one table of `bake` options. The CLI registers its flags from it and a batch manifest's
// fields are read through it (a field is the flag without its dashes), so the two can never
// disagree on a name, a type or a range; the manifest's JSON Schema is generated from it too.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "agmap/pipeline/settings.h"

namespace agmap {

enum class OptionKind {
  flag,  // true/false; on the command line a flag without value
  integer,
  number,
  text,
  path,          // a file path: relative paths in a manifest are relative to its folder
  choice,        // one of OptionSpec::choices
  integer_list,  // repeatable on the command line; a JSON array (or one integer) in a manifest
  number_list,   // comma-separated on the command line; a JSON array in a manifest
  point_list,    // repeatable X,Y,Z on the command line; a JSON array of [x, y, z]
};

struct OptionSpec {
  const char* name;  // "source-vertex"
  OptionKind kind;
  const char* help;
  std::vector<std::string>
      choices;  // choice: the values; number: words allowed beside numbers ("nan")
  double min = -1e300, max = 1e300;  // integer, number, and list elements
};

// Every option of `bake` except input and output.
const std::vector<OptionSpec>& bake_options();
const OptionSpec* find_bake_option(const std::string& name);

// The option's default as the manifest schema gives it (a default BakeSettings, as a texture bake
// has it); null for flags and where there is none (paths, lists, sources) or agmap chooses it
// per input (B). What `bake --help` shows.
nlohmann::json option_default(const OptionSpec& spec);

// Sets one option from its JSON value (a manifest field, or a command-line value converted by
// option_value_from_text). Throws agmap::Error("<name>: <problem>") on a wrong type or range.
// `base_dir` resolves relative paths (empty: leave them as they are).
void apply_option(BakeSettings& settings, const OptionSpec& spec, const nlohmann::json& value,
                  const std::string& base_dir = {});

// The command line's text for an option (every occurrence) as the JSON value apply_option takes.
nlohmann::json option_value_from_text(const OptionSpec& spec,
                                      const std::vector<std::string>& occurrences);

// Every setting as JSON, keyed by option name (plus input and output): for reports, the output's
// extras and the fingerprint that lets batch runs skip unchanged jobs.
nlohmann::json settings_to_json(const BakeSettings& settings);

// settings_to_json without output, paths or folders (input as its file name): what an output's
// extras record, so that the same input and settings give the same bytes wherever they are baked.
nlohmann::json portable_settings(const BakeSettings& settings);

// A JSON Schema (draft 2020-12) of a batch manifest, built from the table.
nlohmann::json manifest_schema();

}  // namespace agmap
