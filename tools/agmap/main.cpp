// agmap: the command-line front end. It parses arguments into pipeline settings and calls one
// pipeline function; all the work lives in src/agmap. The bake flags come from the option table
// in pipeline/options.h, which batch manifests read too.
// Exit codes: 0 success, 1 the job failed (bad input, failed write), 2 bad usage.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <string>
#include <unistd.h>

#include "agmap/error.h"
#include "agmap/io/asset.h"
#include "agmap/io/inspect.h"
#include "agmap/pipeline/bake.h"
#include "agmap/pipeline/batch.h"
#include "agmap/pipeline/options.h"
#include "agmap/pipeline/outputs.h"
#include "agmap/pipeline/progress.h"
#include "agmap/version.h"

namespace {

struct BakeCommand {
  agmap::BakeSettings settings;
  std::map<std::string, std::vector<std::string>> values;  // option name -> every occurrence
  std::map<std::string, int> flags;
  bool quiet = false;
};

void add_bake_options(CLI::App& cmd, BakeCommand& b) {
  cmd.add_option("input", b.settings.input, "Input asset: .gltf, .glb or .obj")->required();
  cmd.add_option("-o,--output", b.settings.output, "Output asset: .glb or .gltf (a .gltf gets its buffers beside it)")
      ->required();
  for (const agmap::OptionSpec& spec : agmap::bake_options()) {
    const std::string flag = std::string("--") + spec.name;
    if (spec.kind == agmap::OptionKind::flag) {
      cmd.add_flag(flag, b.flags[spec.name], spec.help);
      continue;
    }
    CLI::Option* opt = cmd.add_option(flag, b.values[spec.name], spec.help)->allow_extra_args(false);
    if (spec.kind == agmap::OptionKind::choice) opt->check(CLI::IsMember(spec.choices));
    const bool repeatable = spec.kind == agmap::OptionKind::integer_list || spec.kind == agmap::OptionKind::point_list;
    if (!repeatable) opt->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  }
  cmd.add_flag("-q,--quiet", b.quiet, "Print nothing but errors");
}

// Turns the parsed text into settings through the shared table; a bad value is bad usage.
void apply_bake_options(BakeCommand& b) {
  for (const agmap::OptionSpec& spec : agmap::bake_options()) {
    nlohmann::json value;
    if (spec.kind == agmap::OptionKind::flag) {
      if (b.flags[spec.name] == 0) continue;
      value = true;
    } else {
      const auto& occurrences = b.values[spec.name];
      if (occurrences.empty()) continue;
      value = agmap::option_value_from_text(spec, occurrences);
    }
    agmap::apply_option(b.settings, spec, value);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"agmap: anisotropic geodesic maps on 3D assets (glTF 2.0, OBJ)"};
  app.set_version_flag("--version", std::string("agmap ") + AGMAP_VERSION);
  app.require_subcommand(1);

  std::string inspect_input;
  bool inspect_json_flag = false;
  CLI::App* inspect = app.add_subcommand("inspect", "Print meshes, counts, welding and topology of an asset");
  inspect->add_option("input", inspect_input, "Input asset: .gltf, .glb or .obj")->required();
  inspect->add_flag("--json", inspect_json_flag, "Print JSON instead of text");

  BakeCommand bake_command;
  CLI::App* bake = app.add_subcommand("bake", "Compute the AG map of an asset and write it back out");
  add_bake_options(*bake, bake_command);

  std::string manifest, batch_report;
  agmap::BatchOptions batch_options;
  CLI::App* batch = app.add_subcommand("batch", "Run the bake jobs of a JSON manifest in parallel, skipping up-to-date ones");
  batch->add_option("manifest", manifest, "JOBS.json: {\"defaults\": {...}, \"jobs\": [{\"input\": ..., \"output\": ...}]}")
      ->required();
  batch->add_option("-j,--jobs", batch_options.jobs, "Jobs run at once (default: the number of cores)")
      ->check(CLI::Range(1, 1024));
  batch->add_flag("--force", batch_options.force, "Rebake jobs whose outputs are up to date");
  batch->add_option("--report", batch_report, "Write a JSON report of every job");
  batch->add_flag("-q,--quiet", batch_options.quiet, "Print nothing but errors");
  std::string shard_text;
  int shard_count = 0;
  batch->add_option("--shard", shard_text,
                    "Run only shard I/N (I from 0) of the manifest: the jobs whose output path hashes to I modulo N; "
                    "auto: from Slurm array or Kubernetes Indexed Job variables (docs/batch.md)");
  batch->add_option("--shard-count", shard_count, "With --shard auto on Kubernetes: the number of shards (else AGMAP_SHARD_COUNT)")
      ->check(CLI::Range(1, 1000000));
  batch->add_option("--cache", batch_options.cache,
                    "A folder of finished outputs shared by shards and runs, keyed by the bake fingerprint: "
                    "a job found there is copied, not baked");

  std::string merged_report;
  std::vector<std::string> shard_reports;
  bool merge_quiet = false;
  CLI::App* batch_report_cmd = app.add_subcommand(
      "batch-report", "Merge the --report files of a batch's shards; exit code 0 only when every job of the manifest succeeded");
  batch_report_cmd->add_option("output", merged_report, "OUT.json: the merged report")->required();
  batch_report_cmd->add_option("reports", shard_reports, "SHARD.json...: one report per shard")->required();
  batch_report_cmd->add_flag("-q,--quiet", merge_quiet, "Print nothing but errors");

  CLI::App* schema = app.add_subcommand("manifest-schema", "Print the JSON Schema of batch manifests");

  try {
    app.parse(argc, argv);
    if (*bake) apply_bake_options(bake_command);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const agmap::Error& e) {
    std::cerr << "agmap: bake: --" << e.what() << "\nRun with --help for more information.\n";
    return 2;
  }

  try {
    if (*inspect) {
      const agmap::Asset asset = agmap::load_asset(inspect_input);
      if (inspect_json_flag)
        std::cout << agmap::inspect_json(asset).dump(2) << "\n";
      else
        std::cout << agmap::inspect_text(asset);
      return 0;
    }
    if (*schema) {
      std::cout << agmap::manifest_schema().dump(2) << "\n";
      return 0;
    }
    if (*batch) {
      // A shard that cannot be worked out is bad usage (exit 2), before any job runs.
      agmap::Shard shard;
      try {
        if (shard_text == "auto") {
          std::map<std::string, std::string> env;
          for (const std::string& name : agmap::shard_environment_names())
            if (const char* v = std::getenv(name.c_str())) env[name] = v;
          shard = agmap::shard_from_environment(env, shard_count);
        } else if (!shard_text.empty()) {
          shard = agmap::parse_shard(shard_text);
        }
      } catch (const agmap::Error& e) {
        std::cerr << "agmap: batch: " << e.what() << "\n";
        return 2;
      }
      const auto jobs = agmap::read_manifest(manifest);
      batch_options.terminal = isatty(STDOUT_FILENO) != 0;
      if (shard.count > 1 && !batch_options.quiet) {
        std::cout << "agmap: shard " << shard.index << "/" << shard.count << ": "
                  << agmap::jobs_of_shard(jobs, shard).size() << " of " << jobs.size() << " jobs\n";
      }
      agmap::BatchOutcome outcome = agmap::run_batch(agmap::jobs_of_shard(jobs, shard), batch_options);
      outcome.manifest = manifest;
      outcome.manifest_hash = agmap::manifest_hash(manifest);
      outcome.manifest_jobs = static_cast<int>(jobs.size());
      outcome.shard = shard;
      if (!batch_report.empty()) {
        agmap::OutputFiles files;
        files.write_text(batch_report, outcome.report().dump(2) + "\n");
        files.commit();
      }
      return outcome.all_succeeded() ? 0 : 1;
    }
    if (*batch_report_cmd) {
      const agmap::MergedReport merged = agmap::merge_batch_reports(shard_reports);
      agmap::OutputFiles files;
      files.write_text(merged_report, merged.report.dump(2) + "\n");
      files.commit();
      const nlohmann::json& r = merged.report;
      if (!merged.missing.empty()) {
        std::string list;
        for (size_t i = 0; i < merged.missing.size() && i < 20; ++i) list += (i ? ", " : "") + std::to_string(merged.missing[i]);
        if (merged.missing.size() > 20) list += ", ...";
        std::cerr << "agmap: batch-report: " << merged.missing.size() << " of " << r["manifest_jobs"].get<int>()
                  << " jobs are in no report (jobs " << list << "): a shard's report is missing\n";
      }
      for (const auto& j : r["jobs"])
        if (j.value("status", "") == "failed") std::cerr << "agmap: " << j.value("error", j.value("name", "")) << "\n";
      if (!merge_quiet)
        std::cout << "agmap: " << r["manifest_jobs"].get<int>() << " jobs in " << r["shards"].size() << " of "
                  << r["shard_count"].get<int>() << " shards: " << r["baked"].get<int>() << " baked, "
                  << r["skipped"].get<int>() << " skipped, " << r["cached"].get<int>() << " cached, "
                  << r["failed"].get<int>() << " failed, " << merged.missing.size() << " missing\n";
      return merged.all_succeeded ? 0 : 1;
    }
    if (*bake) {
      agmap::ProgressPrinter printer(std::cout, isatty(STDOUT_FILENO) != 0, bake_command.quiet);
      agmap::bake(bake_command.settings, printer.callback());
      printer.finish();
      return 0;
    }
  } catch (const agmap::Error& e) {
    std::cerr << "agmap: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "agmap: internal error: " << e.what() << "\n";
    return 1;
  }
  return 2;
}
