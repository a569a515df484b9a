// bench_workers: what a server's coordination of Slurm workers costs. One job (the expert on
// random demo tasks: short episodes, the coordinator's worst case) runs on the local pool (1 and 2
// threads) and on 1 and 2 gnbench-worker jobs of a Slurm cluster (--executor slurm --workers 0),
// all in one invocation. Per setup it prints episodes per second, the server process's CPU time
// per episode result (its whole cost: leases, renewals, decoding, SQLite), the result's mean size,
// and from those how many workers one server core can feed. It also measures the SQLite store's
// own write rate of such results, the limit behind the coordinator.
//
//   bench_workers [--episodes 300] [--maps DIR --area A --agent G] [--json]  (scripts/bench
//   workers)
// Needs a Slurm cluster: $SLURM_CONF, else it starts scripts/slurm/local-cluster itself (root) and
// stops it after.
#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "proto/gnbench.grpc.pb.h"
#include "server/cli/bench_support.h"
#include "server/jobs/job_store.h"

namespace fs = std::filesystem;
using namespace gnbench;

namespace {

// utime + stime of a process, in seconds (/proc/PID/stat fields 14 and 15).
double CpuSeconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream f(all.substr(all.rfind(')') + 2));
  std::string field;
  double ticks = 0;
  for (int i = 3; i <= 15 && f >> field; ++i) {
    if (i == 14 || i == 15) ticks += std::stod(field);
  }
  return ticks / static_cast<double>(sysconf(_SC_CLK_TCK));
}

struct Row {
  std::string setup;
  int workers = 0;
  int episodes = 0;
  double wall_s = 0, server_cpu_s = 0, result_bytes = 0;
  double eps() const { return episodes / wall_s; }
  double cost_ms() const { return 1000 * server_cpu_s / episodes; }
  // Workers one server core keeps busy: a worker asks for eps()/workers results a second, each
  // costing cost_ms of the server's CPU.
  double feedable() const { return 1000.0 / cost_ms() / (eps() / workers); }
};

std::string g_area = "demo", g_agent = "expert";

proto::JobSpec Job(int episodes, unsigned seed) {
  proto::JobSpec spec;
  spec.add_areas(g_area);
  spec.set_agent(g_agent);
  spec.mutable_tasks()->mutable_random()->set_count(episodes);
  spec.set_seed(seed);
  return spec;
}

// Submits and waits; returns the wall seconds.
double RunJob(const std::string& address, const proto::JobSpec& spec, std::string* id) {
  auto stub =
      proto::Benchmark::NewStub(grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  const auto t0 = std::chrono::steady_clock::now();
  grpc::ClientContext ctx;
  proto::SubmitRequest q;
  *q.mutable_spec() = spec;
  proto::SubmitResponse r;
  if (grpc::Status s = stub->Submit(&ctx, q, &r); !s.ok())
    throw std::runtime_error("submit: " + s.error_message());
  *id = r.job().id();
  for (;;) {
    grpc::ClientContext wctx;
    proto::WatchRequest w;
    w.set_job(*id);
    auto reader = stub->Watch(&wctx, w);
    proto::JobEvent e;
    proto::JobState state = proto::JOB_QUEUED;
    while (reader->Read(&e)) state = e.job().state();
    reader->Finish();
    if (state == proto::JOB_DONE) break;
    if (state == proto::JOB_FAILED || state == proto::JOB_CANCELLED)
      throw std::runtime_error("job " + *id + " ended " + proto::JobState_Name(state));
  }
  return Since(t0);
}

double MeanResultBytes(const std::string& db, const std::string& job) {
  JobStore store(db);
  double bytes = 0;
  const auto episodes = store.LoadEpisodes(job);
  for (const auto& e : episodes) bytes += static_cast<double>(e.ByteSizeLong());
  return episodes.empty() ? 0 : bytes / static_cast<double>(episodes.size());
}

// A Slurm cluster of our own for the run (its folder), unless $SLURM_CONF names one ("").
std::string StartCluster(const fs::path& tmp) {
  if (std::getenv("SLURM_CONF")) return "";
  const std::string cluster = (tmp / "cluster").string();
  const std::string script = std::string(GNBENCH_SOURCE_DIR) + "/scripts/slurm/local-cluster";
  FILE* p = popen((script + " start " + cluster).c_str(), "r");
  char line[512] = {0};
  std::string out;
  while (p && fgets(line, sizeof line, p)) out += line;
  if (!p || pclose(p) != 0) throw std::runtime_error("local-cluster start failed: " + out);
  setenv("SLURM_CONF", (cluster + "/slurm.conf").c_str(), 1);
  return cluster;
}

void StopCluster(const std::string& cluster) {
  if (cluster.empty()) return;
  std::system(
      (std::string(GNBENCH_SOURCE_DIR) + "/scripts/slurm/local-cluster stop " + cluster).c_str());
}

// One setup: a server with `n` local threads or Slurm workers, a warm-up job, then the measured
// one.
Row MeasureSetup(const fs::path& bin, const fs::path& tmp, const std::string& maps,
                 const std::string& setup, int n, int episodes) {
  const std::string db = (tmp / (setup + std::to_string(n) + ".db")).string();
  std::vector<std::string> args = {"--port", "0", "--db", db};
  if (!maps.empty()) args.insert(args.end(), {"--maps", fs::absolute(maps).string()});
  if (setup == "local") {
    args.insert(args.end(), {"--workers", std::to_string(n)});
  } else {
    args.insert(args.end(),
                {"--workers", "0", "--executor", "slurm", "--slurm-workers", std::to_string(n)});
  }
  Row row;
  row.setup = setup == "local" ? "local pool" : "slurm workers";
  row.workers = n;
  row.episodes = episodes;
  std::string id;
  {
    Child server;
    StartServer(bin / "gnbench-server", args, &server, true);
    RunJob(server.address, Job(4, 100), &id);  // the workers up and warm
    const double cpu0 = CpuSeconds(server.pid);
    row.wall_s = RunJob(server.address, Job(episodes, 101), &id);  // the same job each time
    row.server_cpu_s = CpuSeconds(server.pid) - cpu0;
  }  // stopped: its store may be opened
  row.result_bytes = MeanResultBytes(db, id);
  return row;
}

// The store alone: results of the measured size (the last setup's) committed one by one, as the
// server does; results per second.
double StoreRate(const fs::path& tmp) {
  const std::string db = (tmp / "store.db").string();
  JobStore store(db);
  JobStore src((tmp / "slurm2.db").string());
  const auto jobs = src.ListJobs("");
  const auto sample = src.LoadEpisodes(jobs.front().id());
  proto::JobInfo info;
  info.set_owner("bench");
  const std::string job = store.CreateJob(info);
  const int n = 2000;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    proto::EpisodeResult r = sample[static_cast<size_t>(i) % sample.size()];
    r.set_index(i);
    store.SaveEpisode(job, r);
  }
  return n / Since(t0);
}

void Print(const std::vector<Row>& rows, double store_rate, bool json) {
  if (json) {
    nlohmann::ordered_json j = nlohmann::ordered_json::array();
    for (const Row& r : rows) {
      j.push_back({{"setup", r.setup},
                   {"workers", r.workers},
                   {"episodes", r.episodes},
                   {"episodes_per_s", r.eps()},
                   {"server_cpu_ms_per_episode", r.cost_ms()},
                   {"result_bytes", r.result_bytes},
                   {"workers_one_core_feeds", r.feedable()}});
    }
    std::printf(
        "%s\n",
        nlohmann::ordered_json{{"runs", j}, {"store_results_per_s", store_rate}}.dump(1).c_str());
    return;
  }
  std::printf("%-14s %7s %9s %11s %12s %13s %14s\n", "setup", "workers", "episodes", "episodes/s",
              "vs local 1", "server ms/ep", "result bytes");
  for (const Row& r : rows) {
    std::printf("%-14s %7d %9d %11.1f %11.2fx %13.2f %14.0f\n", r.setup.c_str(), r.workers,
                r.episodes, r.eps(), r.eps() / rows[0].eps(), r.cost_ms(), r.result_bytes);
  }
  const Row& s = rows.back();
  std::printf(
      "\ncoordinator (slurm, 2 workers): %.2f ms of server CPU per episode result; a worker "
      "returns %.1f results/s,\nso one server core feeds about %.0f such workers. SQLite "
      "alone commits %.0f results/s (%.0f bytes each).\n",
      s.cost_ms(), s.eps() / s.workers, s.feedable(), store_rate, s.result_bytes);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_workers: the coordinator's cost of Slurm workers"};
  int episodes = 300;
  bool json = false;
  app.add_option("--episodes", episodes, "episodes per job")->check(CLI::Range(20, 100000));
  app.add_flag("--json", json, "print JSON instead of the table");
  std::string maps;
  app.add_option("--maps", maps, "folder of area bundles (for --area)");
  app.add_option("--area", g_area, "the job's area (default: demo)");
  app.add_option("--agent", g_agent, "the job's agent (default: expert)");
  CLI11_PARSE(app, argc, argv);
  const fs::path bin = fs::read_symlink("/proc/self/exe").parent_path();
  const fs::path tmp = fs::temp_directory_path() / ("bench_workers." + std::to_string(getpid()));
  fs::create_directories(tmp);
  std::string cluster;
  try {
    cluster = StartCluster(tmp);
    std::vector<Row> rows;
    for (const auto& [setup, n] : std::vector<std::pair<std::string, int>>{
             {"local", 1}, {"local", 2}, {"slurm", 1}, {"slurm", 2}}) {
      rows.push_back(MeasureSetup(bin, tmp, maps, setup, n, episodes));
    }
    Print(rows, StoreRate(tmp), json);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_workers: %s\n", e.what());
    StopCluster(cluster);
    return 1;
  }
  StopCluster(cluster);
  std::error_code ec;
  fs::remove_all(tmp, ec);
  return 0;
}
