// End to end: `agmap batch` beyond one machine. Sharded runs against one unsharded run, byte for
// byte; `--shard auto` from Slurm and Kubernetes variables; `batch-report`; the shared cache;
// the Kubernetes sample's pod command run here for every index; the Dockerfile read; and a real
// one-node Slurm (slurmctld, slurmd and munge started here) running samples/slurm.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "support/paths.h"
#include "support/run.h"

using namespace agmap::test;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

// Seven small jobs of every output kind: .glb, .gltf with its .bin, a texture and its preview,
// curves JSON, value dumps, OBJ input, l1 and euclidean speeds. About 2 s to bake on one core.
// The manifest writes outputs under out/, relative to its folder, so a copy of it in another
// folder makes the same shards (the partition hashes the output path as written).
std::string write_farm_manifest(const std::string& dir) {
  fs::create_directories(dir + "/out/tex");
  const json doc = {
      {"defaults", {{"metric", "euclidean"}, {"source-vertex", {0}}}},
      {"jobs",
       json::array({
           {{"input", shared_data("gltf/Box/glTF-Binary/Box.glb")}, {"output", "out/box.glb"}},
           {{"input", shared_data("gltf/BoxTextured/glTF/BoxTextured.gltf")},
            {"output", "out/box_textured.glb"},
            {"texture", "out/tex/box_textured.png"},
            {"preview", "out/tex/box_textured_preview.png"},
            {"texture-size", 64}},
           {{"input", shared_data("gltf/Duck/glTF/Duck.gltf")},
            {"output", "out/duck.gltf"},
            {"isocontours", 4},
            {"curves-json", "out/duck_curves.json"}},
           {{"input", shared_data("gltf/Duck/glTF-Binary/Duck.glb")},
            {"output", "out/duck_l1.glb"},
            {"metric", "l1"},
            {"dump-values", "out/duck_l1.txt"}},
           {{"input", shared_data("meshes/woody.obj")}, {"output", "out/woody.glb"}, {"paths", 3}},
           {{"input", shared_data("gltf/Fox/glTF-Binary/Fox.glb")}, {"output", "out/fox.glb"}},
           {{"input",
             shared_data("gltf/SimpleSparseAccessor/glTF-Embedded/SimpleSparseAccessor.gltf")},
            {"output", "out/sparse.glb"}},
       })}};
  write_text(dir + "/jobs.json", doc.dump(2));
  return dir + "/jobs.json";
}
constexpr int farm_jobs = 7;

// Every regular file under dir, by relative path, with its bytes.
std::map<std::string, std::string> tree_bytes(const std::string& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file())
      out[fs::relative(e.path(), dir).generic_string()] = read_text(e.path().string());
  return out;
}

// The outputs of an unsharded run of the farm manifest, made once per process. ctest runs each
// test case in a process of its own, maybe at once: each gets a folder of its own.
const std::map<std::string, std::string>& unsharded_outputs() {
  static const std::map<std::string, std::string> outputs = [] {
    const std::string dir = scratch_dir("farm_unsharded_" + std::to_string(::getpid()));
    const RunResult r = run_agmap({"batch", write_farm_manifest(dir), "--quiet", "--jobs", "2",
                                   "--report", dir + "/report.json"});
    // One CI run (ASan, ctest -j2, session 7) saw exit 134 here and 80 reruns did not: say why.
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == 0);
    const json report = json::parse(read_text(dir + "/report.json"));
    REQUIRE(report["baked"] == farm_jobs);
    auto bytes = tree_bytes(dir + "/out");
    fs::remove_all(dir);
    return bytes;
  }();
  return outputs;
}

void check_same_outputs(const std::string& out_dir) {
  const auto got = tree_bytes(out_dir);
  const auto& want = unsharded_outputs();
  // 7 outputs, a .bin, a texture and its preview, curves, values: 12 files.
  CHECK(want.size() == 12);
  std::set<std::string> got_names, want_names;
  for (const auto& [n, b] : got) got_names.insert(n);
  for (const auto& [n, b] : want) want_names.insert(n);
  REQUIRE(got_names == want_names);
  for (const auto& [name, bytes] : want) {
    INFO(name);
    CHECK(got.at(name) == bytes);
  }
}

json read_json(const std::string& path) { return json::parse(read_text(path)); }

}  // namespace

TEST_CASE(
    "batch --shard I/N: N = 1, 3, 4 make the bytes of one unsharded run, each job in one shard") {
  for (int n : {1, 3, 4}) {
    INFO(n << " shards");
    const std::string dir = scratch_dir("farm_shards_" + std::to_string(n));
    const std::string manifest = write_farm_manifest(dir);
    std::vector<std::string> reports;
    std::set<int> seen;
    int nonempty = 0;
    for (int i = 0; i < n; ++i) {
      const std::string report = dir + "/shard-" + std::to_string(i) + ".json";
      const RunResult r =
          run_agmap({"batch", manifest, "--shard", std::to_string(i) + "/" + std::to_string(n),
                     "--jobs", "1", "--report", report});
      INFO(r.err);
      REQUIRE(r.exit_code == 0);
      if (n > 1)
        CHECK_THAT(r.out, Catch::Contains("shard " + std::to_string(i) + "/" + std::to_string(n)));
      const json rep = read_json(report);
      CHECK(rep["shard"]["index"] == i);
      CHECK(rep["shard"]["count"] == n);
      CHECK(rep["manifest_jobs"] == farm_jobs);
      nonempty += !rep["jobs"].empty();
      for (const json& j : rep["jobs"]) {
        CHECK(j["status"] == "baked");
        CHECK(seen.insert(j["job"].get<int>()).second);
      }
      reports.push_back(report);
    }
    CHECK(seen.size() == static_cast<size_t>(farm_jobs));
    CHECK(nonempty ==
          std::min(n, 3));  // measured: 3 of 3 and 3 of 4 shards have jobs (2, 2, 3; 3, 0, 2, 2)
    check_same_outputs(dir + "/out");

    std::vector<std::string> merge_args{"batch-report", dir + "/all.json"};
    merge_args.insert(merge_args.end(), reports.begin(), reports.end());
    const RunResult merged = run_agmap(merge_args);
    CHECK(merged.exit_code == 0);
    CHECK_THAT(merged.out,
               Catch::Contains("7 jobs in " + std::to_string(n) + " of " + std::to_string(n) +
                               " shards: 7 baked, 0 skipped, 0 cached, 0 failed, 0 missing"));
    const json all = read_json(dir + "/all.json");
    CHECK(all["all_succeeded"] == true);
    REQUIRE(all["jobs"].size() == static_cast<size_t>(farm_jobs));
    for (int k = 0; k < farm_jobs; ++k) CHECK(all["jobs"][k]["job"] == k + 1);

    if (n == 4) {
      // A shard's report left out: its jobs are missing and the exit code says so.
      // Measured: shard 2 of 4 has jobs 4 and 7 (duck_l1.glb, sparse.glb).
      const RunResult partial =
          run_agmap({"batch-report", dir + "/partial.json", reports[0], reports[1], reports[3]});
      CHECK(partial.exit_code == 1);
      CHECK_THAT(partial.err, Catch::Contains("2 of 7 jobs are in no report (jobs 4, 7)"));
      CHECK(read_json(dir + "/partial.json")["missing_shards"] == json::array({2}));
      // A rerun of every shard skips everything.
      const RunResult again = run_agmap(
          {"batch", manifest, "--shard", "2/4", "--quiet", "--report", dir + "/again.json"});
      CHECK(again.exit_code == 0);
      // Held in a local: a range-for over read_json(...)["jobs"] would walk a destroyed temporary.
      const json again_report = read_json(dir + "/again.json");
      for (const json& j : again_report["jobs"]) CHECK(j["status"] == "skipped");
    }
  }
}

TEST_CASE("batch --shard auto: Slurm and Kubernetes variables, bad shards are usage errors") {
  const std::string dir = scratch_dir("farm_auto");
  const std::string manifest = write_farm_manifest(dir);
  // The same partition as --shard 1/3, found from a Slurm array numbered from 1 (--array=1-3).
  const RunResult slurm = run({"env", "SLURM_ARRAY_TASK_ID=2", "SLURM_ARRAY_TASK_COUNT=3",
                               "SLURM_ARRAY_TASK_MIN=1", agmap_binary(), "batch", manifest,
                               "--shard", "auto", "--quiet", "--report", dir + "/slurm.json"});
  CHECK(slurm.exit_code == 0);
  const json s = read_json(dir + "/slurm.json");
  CHECK(s["shard"] == json({{"index", 1}, {"count", 3}}));
  const RunResult k8s = run({"env", "-u", "SLURM_ARRAY_TASK_ID", "JOB_COMPLETION_INDEX=1",
                             "AGMAP_SHARD_COUNT=3", agmap_binary(), "batch", manifest, "--shard",
                             "auto", "--quiet", "--report", dir + "/k8s.json"});
  CHECK(k8s.exit_code == 0);
  const json k = read_json(dir + "/k8s.json");
  CHECK(k["shard"] == json({{"index", 1}, {"count", 3}}));
  CHECK(k["jobs"].size() == s["jobs"].size());
  for (const json& j : k["jobs"]) CHECK(j["status"] == "skipped");  // the Slurm run baked them

  struct Bad {
    std::vector<std::string> env, args;
    std::string words;
  };
  const std::vector<Bad> bad = {
      {{}, {"--shard", "auto"}, "neither SLURM_ARRAY_TASK_ID"},
      {{"JOB_COMPLETION_INDEX=0"}, {"--shard", "auto"}, "--shard-count N or AGMAP_SHARD_COUNT"},
      {{}, {"--shard", "3/3"}, "the index must be 0..2"},
      {{}, {"--shard", "one"}, "expected I/N"},
  };
  for (const Bad& b : bad) {
    std::vector<std::string> cmd{"env",
                                 "-u",
                                 "SLURM_ARRAY_TASK_ID",
                                 "-u",
                                 "JOB_COMPLETION_INDEX",
                                 "-u",
                                 "AGMAP_SHARD_COUNT"};
    cmd.insert(cmd.end(), b.env.begin(), b.env.end());
    cmd.push_back(agmap_binary());
    cmd.push_back("batch");
    cmd.push_back(manifest);
    cmd.insert(cmd.end(), b.args.begin(), b.args.end());
    const RunResult r = run(cmd);
    INFO(b.words);
    CHECK(r.exit_code == 2);
    REQUIRE(r.err_lines().size() == 1);
    CHECK_THAT(r.err, Catch::Contains(b.words));
  }
}

TEST_CASE(
    "batch --cache: a second batch into another folder bakes nothing and writes the same bytes") {
  const std::string dir = scratch_dir("farm_cache");
  const std::string cache = dir + "/cache";
  for (const char* run_name : {"first", "second"}) {
    const std::string folder = dir + "/" + run_name;
    const RunResult r = run_agmap({"batch", write_farm_manifest(folder), "--cache", cache, "--jobs",
                                   "2", "--quiet", "--report", folder + "/report.json"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const json rep = read_json(folder + "/report.json");
    CHECK(rep[std::string(run_name) == "first" ? "baked" : "cached"] == farm_jobs);
    check_same_outputs(folder + "/out");
  }
  // A failed job in a merged report: exit code 1.
  const json broken = {{"jobs", json::array({{{"input", "missing.glb"},
                                              {"output", "out/missing.glb"},
                                              {"source-vertex", {0}}}})}};
  fs::create_directories(dir + "/broken/out");
  write_text(dir + "/broken/jobs.json", broken.dump());
  CHECK(
      run_agmap({"batch", dir + "/broken/jobs.json", "--quiet", "--report", dir + "/broken/r.json"})
          .exit_code == 1);
  const RunResult merged =
      run_agmap({"batch-report", dir + "/broken/all.json", dir + "/broken/r.json"});
  CHECK(merged.exit_code == 1);
  CHECK_THAT(merged.err, Catch::Contains("missing.glb"));
}

namespace {

// The YAML as JSON, through python3-yaml (scripts/install-deps installs it).
json yaml_documents(const std::string& path) {
  const RunResult r =
      run({"python3", "-c",
           "import json, sys, yaml; print(json.dumps(list(yaml.safe_load_all(open(sys.argv[1])))))",
           path});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  return json::parse(r.out);
}

}  // namespace

TEST_CASE(
    "samples/kubernetes: an Indexed Job whose pod command, run here for every index, makes the "
    "unsharded bytes") {
  const json docs = yaml_documents(source_dir("samples/kubernetes/bake-indexed-job.yaml"));
  REQUIRE(docs.size() == 1);
  const json& job = docs[0];
  CHECK(job["apiVersion"] == "batch/v1");
  CHECK(job["kind"] == "Job");
  const json& spec = job["spec"];
  CHECK(spec["completionMode"] == "Indexed");
  REQUIRE(spec["completions"].is_number_integer());
  const int completions = spec["completions"];
  CHECK(completions >= 2);
  CHECK(spec["parallelism"].get<int>() <= completions);
  const json& pod = spec["template"]["spec"];
  CHECK((pod["restartPolicy"] == "Never" ||
         pod["restartPolicy"] == "OnFailure"));  // a Job's pods must not restart always
  REQUIRE(pod["containers"].size() == 1);
  const json& container = pod["containers"][0];
  CHECK(container["image"].is_string());
  std::map<std::string, std::string> env;
  for (const json& e : container["env"]) env[e["name"]] = e["value"];
  CHECK(env.at("AGMAP_SHARD_COUNT") ==
        std::to_string(completions));  // the shard count is the Job's completions
  // Every volume mounted is declared.
  std::set<std::string> volumes;
  for (const json& v : pod["volumes"]) volumes.insert(v["name"].get<std::string>());
  for (const json& m : container["volumeMounts"])
    CHECK(volumes.count(m["name"].get<std::string>()) == 1);
  std::vector<std::string> command = container["command"];
  REQUIRE(!command.empty());
  const std::string script = command.back();
  CHECK_THAT(script, Catch::Contains("--shard auto"));

  // The pods, one after the other, with /data a folder here and agmap on PATH.
  const std::string data = scratch_dir("farm_kubernetes");
  write_farm_manifest(data);
  const std::string path =
      fs::path(agmap_binary()).parent_path().string() + ":" + std::getenv("PATH");
  for (int index = 0; index < completions; ++index) {
    std::vector<std::string> cmd{"env",
                                 "-u",
                                 "SLURM_ARRAY_TASK_ID",
                                 "PATH=" + path,
                                 "AGMAP_DATA=" + data,
                                 "JOB_COMPLETION_INDEX=" + std::to_string(index)};
    for (const auto& [name, value] : env)
      if (name != "AGMAP_DATA") cmd.push_back(name + "=" + value);
    cmd.insert(cmd.end(), command.begin(), command.end());
    const RunResult r = run(cmd);
    INFO("index " << index << ": " << r.err);
    CHECK(r.exit_code == 0);
  }
  check_same_outputs(data + "/out");
  std::vector<std::string> merge{"batch-report", data + "/all.json"};
  for (int index = 0; index < completions; ++index)
    merge.push_back(data + "/reports/shard-" + std::to_string(index) + ".json");
  CHECK(run_agmap(merge).exit_code == 0);
  CHECK(fs::is_directory(data + "/cache"));
}

TEST_CASE("Dockerfile: Debian 12, built as scripts/setup builds it, runtime packages that exist") {
  // docker cannot run on these machines: read the file, and check the runtime stage's package list
  // here.
  const std::string text = read_text(source_dir("Dockerfile"));
  std::vector<std::string> from;
  const std::regex from_line(R"((?:^|\n)FROM\s+(\S+))");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), from_line);
       it != std::sregex_iterator(); ++it)
    from.push_back((*it)[1]);
  REQUIRE(from.size() == 2);
  for (const std::string& image : from)
    CHECK(std::regex_match(image, std::regex(R"(debian:(12|bookworm)(-slim)?)")));
  CHECK_THAT(text, Catch::Contains("RUN scripts/setup"));
  CHECK_THAT(text, Catch::Contains("scripts/runtime-packages build/agmap build/libagmap_oiio.so"));
  CHECK_THAT(text,
             Catch::Contains("COPY --from=build /src/agmap/build/agmap /usr/local/bin/agmap"));
  // The installed layout in which agmap finds its OpenImageIO module (bake/texture_file.cpp).
  CHECK_THAT(text, Catch::Contains("COPY --from=build /src/agmap/build/libagmap_oiio.so "
                                   "/usr/local/lib/agmap/libagmap_oiio.so"));
  CHECK_THAT(text, Catch::Contains("ENTRYPOINT [\"agmap\"]"));
  const std::string module = (fs::path(agmap_binary()).parent_path() / "libagmap_oiio.so").string();
  REQUIRE(fs::exists(module));
  // What the second stage installs: Debian packages, among them the libraries agmap and its module
  // link.
  const RunResult r = run({source_dir("scripts/runtime-packages"), agmap_binary(), module});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  for (const char* p : {"libopenimageio2.4", "libtbb12", "libstdc++6"})
    CHECK_THAT(r.out, Catch::Contains(p));
  std::stringstream ss(r.out);
  std::string package;
  while (std::getline(ss, package)) CHECK(run({"dpkg-query", "-W", package}).exit_code == 0);
  // Every file the build stage copies is in the repository (the context) and not left out by
  // .dockerignore.
  for (const char* f :
       {"scripts/setup", "scripts/install-deps", "CMakeLists.txt", "samples/duck/Duck.glb"})
    CHECK(fs::exists(source_dir(f)));
}

namespace {

int free_port() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  int port = 0;
  if (::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len) == 0)
    port = ntohs(a.sin_port);
  ::close(s);
  return port;
}

bool on_path(const std::string& name) {
  return run({"sh", "-c", "command -v " + name}).exit_code == 0;
}

std::string tail(const std::string& path) {
  if (!fs::exists(path)) return path + ": none";
  const std::string t = read_text(path);
  return path + ":\n" + t.substr(t.size() > 3000 ? t.size() - 3000 : 0);
}

// A one-node Slurm cluster on localhost: munged, slurmctld and slurmd with their state, logs and
// key in `dir`, each under `timeout` so that nothing outlives a killed test by more than 5 min.
// The destructor stops them all.
struct LocalSlurm {
  std::string dir, conf, socket;
  explicit LocalSlurm(const std::string& d)
      : dir(d), conf(d + "/slurm.conf"), socket(d + "/munge/socket") {
    for (const char* sub : {"munge", "state", "spool", "log"})
      fs::create_directories(dir + "/" + sub);
    fs::permissions(dir + "/munge", fs::perms::owner_all);
    REQUIRE(run({"mungekey", "--create", "--keyfile=" + dir + "/munge/munge.key", "--force"})
                .exit_code == 0);
    std::ofstream c(conf);
    c << "ClusterName=agmaptest\nSlurmctldHost=localhost\n"
      << "SlurmctldPort=" << free_port() << "\nSlurmdPort=" << free_port() << "\n"
      << "SlurmUser=root\nSlurmdUser=root\nAuthType=auth/munge\nCredType=cred/munge\n"
      << "AuthInfo=socket=" << socket << "\n"
      << "StateSaveLocation=" << dir << "/state\nSlurmdSpoolDir=" << dir << "/spool\n"
      << "SlurmctldPidFile=" << dir << "/slurmctld.pid\nSlurmdPidFile=" << dir << "/slurmd.pid\n"
      << "SlurmctldLogFile=" << dir << "/log/slurmctld.log\nSlurmdLogFile=" << dir
      << "/log/slurmd.log\n"
      // No cgroups or accounting: a container or a CI machine has neither set up.
      << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/"
         "none\nJobAcctGatherType=jobacct_gather/none\n"
      << "AccountingStorageType=accounting_storage/none\nJobCompType=jobcomp/"
         "none\nMpiDefault=none\n"
      << "SchedulerType=sched/backfill\nSelectType=select/cons_tres\nSelectTypeParameters=CR_Core\n"
      << "ReturnToService=2\nSlurmctldDebug=info\nSlurmdDebug=info\n"
      << "NodeName=localhost NodeHostname=localhost NodeAddr=127.0.0.1 CPUs=2 RealMemory=1000 "
         "State=UNKNOWN\n"
      << "PartitionName=agmap Nodes=localhost Default=YES MaxTime=INFINITE State=UP\n";
    c.close();
    daemon("munged",
           {"munged", "--foreground", "--force", "--key-file=" + dir + "/munge/munge.key",
            "--socket=" + socket, "--pid-file=" + dir + "/munge/pid",
            "--log-file=" + dir + "/log/munged.log", "--seed-file=" + dir + "/munge/seed"});
    wait_for([&] { return fs::exists(socket); }, "munged", dir + "/log/munged.log");
    daemon("slurmctld", {"slurmctld", "-D", "-i", "-f", conf});
    daemon("slurmd", {"slurmd", "-D", "-f", conf, "-N", "localhost"});
    wait_for(
        [&] {
          return run({"env", "SLURM_CONF=" + conf, "sinfo", "-h", "-o", "%T"}).out.find("idle") !=
                 std::string::npos;
        },
        "the node (sinfo says idle)", dir + "/log/slurmctld.log");
  }
  ~LocalSlurm() {
    run({"env", "SLURM_CONF=" + conf, "scontrol", "shutdown"});
    for (const auto& [name, pidfile] : pids) {
      // `timeout` relays the signal to the daemon it runs.
      if (fs::exists(pidfile)) run({"sh", "-c", "kill $(cat '" + pidfile + "') 2>/dev/null; true"});
    }
    for (int i = 0; i < 50 && still_running(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  bool still_running() {
    for (const auto& [name, pidfile] : pids)
      if (fs::exists(pidfile) &&
          run({"sh", "-c", "kill -0 $(cat '" + pidfile + "') 2>/dev/null"}).exit_code == 0)
        return true;
    return false;
  }
  void daemon(const std::string& name, const std::vector<std::string>& args) {
    std::string cmd = "timeout 300 ";
    for (const auto& a : args) cmd += "'" + a + "' ";
    const std::string pidfile = dir + "/" + name + ".timeout.pid";
    cmd += ">'" + dir + "/log/" + name + ".out' 2>&1 & echo $! >'" + pidfile + "'";
    REQUIRE(run({"sh", "-c", cmd}).exit_code == 0);
    pids.emplace_back(name, pidfile);
  }
  template <class F>
  void wait_for(F ready, const std::string& what, const std::string& log) {
    for (int i = 0; i < 300; ++i) {
      if (ready()) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    FAIL("Slurm: " << what << " not ready after 30 s\n"
                   << tail(log) << "\n"
                   << tail(dir + "/log/slurmd.log"));
  }
  std::vector<std::pair<std::string, std::string>> pids;
};

}  // namespace

TEST_CASE(
    "samples/slurm: a real one-node Slurm runs the array over the manifest, the bytes of one "
    "unsharded run") {
  if (const char* with = std::getenv("AGMAP_WITH_SLURM"); with && std::string(with) == "0") {
    WARN("AGMAP_WITH_SLURM=0: the Slurm test is left out");
    return;
  }
  for (const char* tool :
       {"munged", "mungekey", "slurmctld", "slurmd", "sbatch", "sinfo", "scontrol"})
    if (!on_path(tool))
      FAIL(std::string(tool) +
           " is not installed: scripts/install-deps installs slurm-wlm and munge");
  const std::string dir = scratch_dir("farm_slurm");
  const std::string manifest = write_farm_manifest(dir + "/assets");
  LocalSlurm slurm(dir + "/slurm");
  const int tasks = 3;
  // As docs/batch.md runs it: the array, then the merge as a job that waits for the whole array.
  const RunResult array =
      run({"env", "SLURM_CONF=" + slurm.conf, "AGMAP=" + agmap_binary(),
           "AGMAP_REPORTS=" + dir + "/reports", "sbatch", "--parsable",
           "--array=0-" + std::to_string(tasks - 1), "--cpus-per-task=1", "--chdir=" + dir,
           "--output=" + dir + "/task-%a.log", source_dir("samples/slurm/bake-array.sbatch"),
           manifest, dir + "/cache"});
  INFO(array.out << array.err);
  REQUIRE(array.exit_code == 0);
  const std::string job_id = array.out.substr(0, array.out.find_first_of(";\n"));
  const RunResult merge =
      run({"env", "SLURM_CONF=" + slurm.conf, "timeout", "240", "sbatch", "--wait",
           "--dependency=afterany:" + job_id, "--chdir=" + dir, "--output=" + dir + "/merge.log",
           "--wrap", "'" + agmap_binary() + "' batch-report all.json reports/shard-*.json"});
  INFO(merge.out << merge.err << tail(dir + "/merge.log") << tail(dir + "/task-0.log")
                 << tail(dir + "/slurm/log/slurmctld.log"));
  REQUIRE(merge.exit_code == 0);
  CHECK_THAT(read_text(dir + "/merge.log"), Catch::Contains("7 jobs in 3 of 3 shards: 7 baked"));
  for (int t = 0; t < tasks; ++t) {
    const std::string report = dir + "/reports/shard-" + std::to_string(t) + ".json";
    REQUIRE(fs::exists(report));
    CHECK(read_json(report)["shard"] == json({{"index", t}, {"count", tasks}}));
  }
  const json all = read_json(dir + "/all.json");
  CHECK(all["baked"] == farm_jobs);
  CHECK(all["all_succeeded"] == true);
  check_same_outputs(dir + "/assets/out");
}
