// agmap: the command-line front end. It parses arguments into pipeline settings and calls one
// pipeline function; all the work lives in src/agmap. The bake flags come from the option table
// in pipeline/options.h, which batch manifests read too.
// Exit codes: 0 success, 1 the job failed (bad input, failed write), 2 bad usage.
#include <tbb/global_control.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "agmap/error.h"
#include "agmap/io/asset.h"
#include "agmap/io/inspect.h"
#include "agmap/io/point_cloud.h"
#include "agmap/pipeline/bake.h"
#include "agmap/pipeline/bake_points.h"
#include "agmap/pipeline/batch.h"
#include "agmap/pipeline/fingerprint.h"
#include "agmap/pipeline/options.h"
#include "agmap/pipeline/outputs.h"
#include "agmap/pipeline/progress.h"

namespace {

struct BakeCommand {
  agmap::BakeSettings settings;
  std::map<std::string, std::vector<std::string>> values;  // option name -> every occurrence
  std::map<std::string, int> flags;
  bool quiet = false;
};

// What --help shows after a value option: its type, as gltfpack's help does.
const char* type_name(agmap::OptionKind kind) {
  switch (kind) {
    case agmap::OptionKind::integer:
      return "INT";
    case agmap::OptionKind::number:
      return "FLOAT";
    case agmap::OptionKind::text:
      return "TEXT";
    case agmap::OptionKind::path:
      return "PATH";
    case agmap::OptionKind::choice:
      return "NAME";
    case agmap::OptionKind::integer_list:
      return "INT ...";
    case agmap::OptionKind::number_list:
      return "FLOAT,...";
    case agmap::OptionKind::point_list:
      return "X,Y,Z ...";
    case agmap::OptionKind::flag:
      return "";
  }
  return "VALUE";
}

// The default of an option from the table, as --help shows it ("" when it is chosen per input).
std::string default_text(const nlohmann::json& v) {
  if (v.is_null() || v.is_boolean()) return "";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) {
    const double x = v.get<double>();
    if (std::isnan(x)) return "nan";
    std::ostringstream ss;
    ss << x;
    return ss.str();
  }
  if (v.is_array()) return v.empty() ? "" : v.dump();
  return v.dump();
}

void add_bake_options(CLI::App& cmd, BakeCommand& b) {
  cmd.add_option("input", b.settings.input,
                 "Input asset: .gltf, .glb, .obj or .ply (mesh or point cloud)")
      ->required();
  cmd.add_option(
         "-o,--output", b.settings.output,
         "Output asset: .glb or .gltf (a .gltf gets its buffers beside it); .ply for a .ply input")
      ->required()
      ->type_name("PATH");
  for (const agmap::OptionSpec& spec : agmap::bake_options()) {
    const std::string flag = std::string("--") + spec.name;
    if (spec.kind == agmap::OptionKind::flag) {
      cmd.add_flag(flag, b.flags[spec.name], spec.help);
      continue;
    }
    CLI::Option* opt =
        cmd.add_option(flag, b.values[spec.name], spec.help)->allow_extra_args(false);
    opt->type_name(type_name(spec.kind));
    opt->default_str(default_text(agmap::option_default(spec)));
    if (spec.kind == agmap::OptionKind::choice) opt->check(CLI::IsMember(spec.choices));
    const bool repeatable =
        spec.kind == agmap::OptionKind::integer_list || spec.kind == agmap::OptionKind::point_list;
    // One value per occurrence; the type name says when an option repeats (CLI11 would print
    // "..." after every option that fills a vector).
    opt->expected(1);
    opt->multi_option_policy(repeatable ? CLI::MultiOptionPolicy::TakeAll
                                        : CLI::MultiOptionPolicy::TakeLast);
  }
  cmd.add_flag("-q,--quiet", b.quiet, "Print nothing but errors");
}

// The side files that `-` sends to stdout; at most one may.
std::vector<std::string> stdout_outputs(const agmap::BakeSettings& s) {
  std::vector<std::string> out;
  if (s.report == "-") out.push_back("--report");
  if (s.curves_json == "-") out.push_back("--curves-json");
  if (s.dump_values == "-") out.push_back("--dump-values");
  return out;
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
  CLI::App app{"agmap: anisotropic geodesic maps on 3D assets (glTF 2.0, OBJ, PLY)"};
  app.set_version_flag("--version", agmap::version_line());
  app.require_subcommand(1);

  std::string inspect_input;
  bool inspect_json_flag = false;
  CLI::App* inspect =
      app.add_subcommand("inspect", "Print meshes, counts, welding and topology of an asset");
  inspect->add_option("input", inspect_input, "Input asset: .gltf, .glb, .obj or .ply")->required();
  inspect->add_flag("--json", inspect_json_flag, "Print JSON instead of text");

  BakeCommand bake_command;
  CLI::App* bake =
      app.add_subcommand("bake", "Compute the AG map of an asset and write it back out");
  add_bake_options(*bake, bake_command);
  int threads = 0;
  const std::string threads_help = "Threads of the parallel loops (default: every core)";
  bake->add_option("-t,--threads", threads, threads_help)->check(CLI::Range(1, 1024));

  std::string manifest, batch_report;
  agmap::BatchOptions batch_options;
  CLI::App* batch = app.add_subcommand(
      "batch", "Run the bake jobs of a JSON manifest in parallel, skipping up-to-date ones");
  batch
      ->add_option(
          "manifest", manifest,
          "JOBS.json: {\"defaults\": {...}, \"jobs\": [{\"input\": ..., \"output\": ...}]}")
      ->required();
  batch
      ->add_option("-j,--jobs", batch_options.jobs,
                   "Jobs run at once (default: the number of cores)")
      ->check(CLI::Range(1, 1024));
  batch->add_flag("--force", batch_options.force, "Rebake jobs whose outputs are up to date");
  batch->add_option("-t,--threads", threads, threads_help + "; -j jobs share them")
      ->check(CLI::Range(1, 1024));
  batch->add_option("--report", batch_report, "Write a JSON report of every job ('-': stdout)")
      ->type_name("PATH");
  batch->add_flag("-q,--quiet", batch_options.quiet, "Print nothing but errors");
  std::string shard_text;
  int shard_count = 0;
  batch->add_option("--shard", shard_text,
                    "Run only shard I/N (I from 0) of the manifest: the jobs whose output path "
                    "hashes to I modulo N; "
                    "auto: from Slurm array or Kubernetes Indexed Job variables (docs/batch.md)");
  batch
      ->add_option("--shard-count", shard_count,
                   "With --shard auto on Kubernetes: the number of shards (else AGMAP_SHARD_COUNT)")
      ->check(CLI::Range(1, 1000000));
  batch->add_option(
      "--cache", batch_options.cache,
      "A folder of finished outputs shared by shards and runs, keyed by the bake fingerprint: "
      "a job found there is copied, not baked");

  std::string merged_report;
  std::vector<std::string> shard_reports;
  bool merge_quiet = false;
  CLI::App* batch_report_cmd =
      app.add_subcommand("batch-report",
                         "Merge the --report files of a batch's shards; exit code 0 only when "
                         "every job of the manifest succeeded");
  batch_report_cmd->add_option("output", merged_report, "OUT.json: the merged report")->required();
  batch_report_cmd->add_option("reports", shard_reports, "SHARD.json...: one report per shard")
      ->required();
  batch_report_cmd->add_flag("-q,--quiet", merge_quiet, "Print nothing but errors");

  CLI::App* schema =
      app.add_subcommand("manifest-schema", "Print the JSON Schema of batch manifests");

  try {
    app.parse(argc, argv);
    if (*bake) {
      apply_bake_options(bake_command);
      const std::vector<std::string> to_stdout = stdout_outputs(bake_command.settings);
      if (to_stdout.size() > 1)
        throw agmap::Error(to_stdout[0] + " and " + to_stdout[1] +
                           ": only one output can be '-' (stdout)");
    }
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // CLI11's own line ("--metric: spherical not in {...}") with the prefix agmap's lines have.
    const std::vector<CLI::App*> parsed = app.get_subcommands();
    std::cerr << "agmap: " << (parsed.empty() ? "" : parsed[0]->get_name() + ": ") << e.what()
              << "\nRun with --help for more information.\n";
    return 2;
  } catch (const agmap::Error& e) {
    const std::string what = e.what();
    std::cerr << "agmap: bake: " << (what.rfind("--", 0) == 0 ? "" : "--") << what
              << "\nRun with --help for more information.\n";
    return 2;
  }

  // TBB takes the smallest limit of those alive: batch's own (its -j budget) stays under this one.
  std::unique_ptr<tbb::global_control> thread_limit;
  if (threads > 0)
    thread_limit = std::make_unique<tbb::global_control>(
        tbb::global_control::max_allowed_parallelism, threads);

  try {
    if (*inspect && agmap::is_ply_path(inspect_input)) {
      const agmap::PlyAsset ply = agmap::load_ply(inspect_input);
      if (inspect_json_flag)
        std::cout << agmap::inspect_ply_json(ply).dump(2) << "\n";
      else
        std::cout << agmap::inspect_ply_text(ply);
      return 0;
    }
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
      if (batch_report == "-") batch_options.quiet = true;  // stdout holds the report alone
      batch_options.terminal = isatty(STDOUT_FILENO) != 0;
      if (shard.count > 1 && !batch_options.quiet) {
        std::cout << "agmap: shard " << shard.index << "/" << shard.count << ": "
                  << agmap::jobs_of_shard(jobs, shard).size() << " of " << jobs.size() << " jobs\n";
      }
      agmap::BatchOutcome outcome =
          agmap::run_batch(agmap::jobs_of_shard(jobs, shard), batch_options);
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
        for (size_t i = 0; i < merged.missing.size() && i < 20; ++i)
          list += (i ? ", " : "") + std::to_string(merged.missing[i]);
        if (merged.missing.size() > 20) list += ", ...";
        std::cerr << "agmap: batch-report: " << merged.missing.size() << " of "
                  << r["manifest_jobs"].get<int>() << " jobs are in no report (jobs " << list
                  << "): a shard's report is missing\n";
      }
      for (const auto& j : r["jobs"])
        if (j.value("status", "") == "failed")
          std::cerr << "agmap: " << j.value("error", j.value("name", "")) << "\n";
      if (!merge_quiet)
        std::cout << "agmap: " << r["manifest_jobs"].get<int>() << " jobs in " << r["shards"].size()
                  << " of " << r["shard_count"].get<int>() << " shards: " << r["baked"].get<int>()
                  << " baked, " << r["skipped"].get<int>() << " skipped, " << r["cached"].get<int>()
                  << " cached, " << r["failed"].get<int>() << " failed, " << merged.missing.size()
                  << " missing\n";
      return merged.all_succeeded ? 0 : 1;
    }
    if (*bake) {
      // With an output on stdout, progress moves to stderr so that stdout holds that output alone.
      const bool stdout_taken = !stdout_outputs(bake_command.settings).empty();
      agmap::ProgressPrinter printer(stdout_taken ? std::cerr : std::cout,
                                     isatty(stdout_taken ? STDERR_FILENO : STDOUT_FILENO) != 0,
                                     bake_command.quiet);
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
