// bench_procgen: what a procgen suite costs a gnbench-server at its start, all measured in one
// invocation on a suite of its own (a public split of --public-floors floors, 8 tasks each, and a
// hidden one of --floors floors, --tasks each, as procgen-v1 has them):
//   - the baseline: the server on the same database and suites without --procgen (the splits
//     listed as unavailable);
//   - the first start with --procgen, which writes every floor;
//   - a restart with --procgen, which keeps the floors written.
// Each row: seconds until the server listens and its resident memory then (VmRSS), with their
// ratios to the baseline's, and the floors' disk use.
//
//   bench_procgen [--floors 100] [--tasks 4] [--public-floors 50] [--json]
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "server/cli/bench_support.h"

namespace fs = std::filesystem;
using namespace gnbench;
using Clock = std::chrono::steady_clock;

namespace {

// VmRSS of `pid` in MB.
double ResidentMb(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  throw std::runtime_error("/proc/" + std::to_string(pid) + "/status: no VmRSS");
}

double DiskMb(const fs::path& dir) {
  uintmax_t bytes = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) bytes += e.file_size();
  }
  return static_cast<double>(bytes) / (1024.0 * 1024.0);
}

struct Row {
  std::string what;
  double seconds = 0, rss_mb = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_procgen: a procgen suite's cost at the server's start"};
  int floors = 100, tasks = 4, public_floors = 50;
  bool json = false;
  app.add_option("--floors", floors, "floors of the hidden split")->check(CLI::Range(1, 10000));
  app.add_option("--tasks", tasks, "tasks per hidden floor")->check(CLI::Range(1, 1000));
  app.add_option("--public-floors", public_floors, "floors of the public split (8 tasks each)")
      ->check(CLI::Range(1, 10000));
  app.add_flag("--json", json, "JSON instead of a table");
  CLI11_PARSE(app, argc, argv);
  const fs::path exe = fs::path(argv[0]).parent_path() / "gnbench-server";
  const fs::path dir = fs::temp_directory_path() / ("bench_procgen_" + std::to_string(getpid()));
  fs::create_directories(dir / "suites");
  std::ofstream(dir / "suites" / "bench-pg.yaml")
      << "name: bench-pg\nversion: 1\nsplits:\n"
      << "  - {name: val, procgen: {floors: " << public_floors
      << ", tasks: 8, first_seed: 100001}}\n"
      << "  - {name: test, hidden: true, procgen: {floors: " << floors << ", tasks: " << tasks
      << "}}\n";
  const std::vector<std::string> args = {
      "--port", "0", "--db", (dir / "jobs.db").string(), "--suites", (dir / "suites").string()};
  std::vector<std::string> procgen = args;
  procgen.push_back("--procgen");
  std::vector<Row> rows;
  double disk = 0;
  try {
    auto start = [&](const std::string& what, const std::vector<std::string>& a) {
      const auto t = Clock::now();
      Child server;
      StartServer(exe, a, &server, true);
      rows.push_back({what, Since(t), ResidentMb(server.pid)});
    };
    start("without --procgen (baseline)", args);
    start("--procgen, first start (writes the floors)", procgen);
    disk = DiskMb(dir / "jobs.db.procgen");
    start("--procgen, restart (keeps them)", procgen);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_procgen: %s\n", e.what());
    fs::remove_all(dir);
    return 1;
  }
  fs::remove_all(dir);
  const Row& base = rows[0];
  if (json) {
    nlohmann::ordered_json j = {
        {"floors", floors}, {"tasks", tasks}, {"public_floors", public_floors}, {"disk_mb", disk}};
    for (const Row& r : rows) j["starts"][r.what] = {{"seconds", r.seconds}, {"rss_mb", r.rss_mb}};
    std::printf("%s\n", j.dump(1).c_str());
    return 0;
  }
  std::printf(
      "bench_procgen: a hidden split of %d floors (%d tasks each) and a public one of %d (8 each); "
      "the floors take %.0f MB of disk\n",
      floors, tasks, public_floors, disk);
  std::printf("%-44s %10s %12s %10s %12s\n", "start", "seconds", "vs baseline", "RSS MB",
              "vs baseline");
  for (const Row& r : rows) {
    std::printf("%-44s %10.2f %12.1f %10.0f %12.1f\n", r.what.c_str(), r.seconds,
                r.seconds / base.seconds, r.rss_mb, r.rss_mb / base.rss_mb);
  }
  return 0;
}
