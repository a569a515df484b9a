// bench_idle_workers: what idle workers cost the users of a server. With 0, 100, 1,000 and 5,000
// lease polls waiting for work (Workers.Lease, wait_s 30, as idle gnbench-workers poll), it
// measures a user's ListAreas (200 calls in turn: median and p99 latency), how many polls were
// refused, and the server's threads and resident memory, all in one invocation.
//
//   bench_idle_workers [--polls 0,100,1000,5000] [--calls 200] [--json]  (scripts/bench idle)
#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "proto/gnbench.grpc.pb.h"
#include "server/cli/bench_support.h"

namespace fs = std::filesystem;
using namespace gnbench;

namespace {

struct Row {
  int polls = 0, refused = 0;
  double median_ms = 0, p99_ms = 0;
  long threads = 0, rss_kb = 0;
};

// `n` polls waiting, then `calls` user calls timed; the polls cancelled and awaited after.
Row Measure(const Child& server, int n, int calls) {
  auto channel = grpc::CreateChannel(server.address, grpc::InsecureChannelCredentials());
  auto workers = proto::Workers::NewStub(channel);
  std::vector<std::unique_ptr<grpc::ClientContext>> contexts;
  std::vector<proto::EpisodeLease> leases(n);
  proto::LeaseRequest q;
  q.set_wait_s(30);
  std::mutex mu;
  std::condition_variable cv;
  int answered = 0;
  Row row;
  row.polls = n;
  for (int i = 0; i < n; ++i) {
    contexts.push_back(std::make_unique<grpc::ClientContext>());
    contexts.back()->AddMetadata("authorization", "Bearer bench-worker-token-01");
    workers->async()->Lease(contexts.back().get(), &q, &leases[i], [&](grpc::Status s) {
      std::lock_guard<std::mutex> lock(mu);
      ++answered;
      if (!s.ok() && s.error_code() != grpc::StatusCode::CANCELLED) ++row.refused;
      cv.notify_all();
    });
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500 + n / 5));
  auto users = proto::Areas::NewStub(
      grpc::CreateChannel(server.address, grpc::InsecureChannelCredentials()));
  std::vector<double> ms;
  for (int i = 0; i < calls; ++i) {
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    proto::ListAreasResponse r;
    const auto t = std::chrono::steady_clock::now();
    const grpc::Status s = users->ListAreas(&ctx, {}, &r);
    ms.push_back(s.ok() ? 1000 * Since(t) : 5000.0);  // a refusal counts as the deadline
  }
  std::sort(ms.begin(), ms.end());
  row.median_ms = ms[ms.size() / 2];
  row.p99_ms = ms[std::min(ms.size() - 1, ms.size() * 99 / 100)];
  row.threads = ProcStatus(server.pid, "Threads");
  row.rss_kb = ProcStatus(server.pid, "VmRSS");
  for (auto& c : contexts) c->TryCancel();
  std::unique_lock<std::mutex> lock(mu);
  cv.wait_for(lock, std::chrono::seconds(60), [&] { return answered == n; });
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_idle_workers: users' calls beside idle workers' lease polls"};
  std::vector<int> polls = {0, 100, 1000, 5000};
  int calls = 200;
  bool json = false;
  app.add_option("--polls", polls, "numbers of waiting polls")->delimiter(',');
  app.add_option("--calls", calls, "user calls timed at each")->check(CLI::Range(10, 100000));
  app.add_flag("--json", json, "JSON instead of the table");
  CLI11_PARSE(app, argc, argv);
  const fs::path bin = fs::read_symlink("/proc/self/exe").parent_path();
  const fs::path tokens = fs::temp_directory_path() / ("bench_idle." + std::to_string(getpid()));
  std::ofstream(tokens) << "bench bench-worker-token-01\n";
  std::vector<Row> rows;
  try {
    Child server;
    StartServer(bin / "gnbench-server", {"--workers", "0", "--worker-tokens", tokens.string()},
                &server, /*quiet=*/true);
    for (int n : polls) rows.push_back(Measure(server, n, calls));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_idle_workers: %s\n", e.what());
    fs::remove(tokens);
    return 1;
  }
  fs::remove(tokens);
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const Row& r : rows) {
    j.push_back({{"polls", r.polls},
                 {"refused", r.refused},
                 {"median_ms", r.median_ms},
                 {"p99_ms", r.p99_ms},
                 {"threads", r.threads},
                 {"rss_mb", r.rss_kb / 1024.0}});
  }
  if (json) {
    std::printf("%s\n", j.dump(1).c_str());
    return 0;
  }
  std::printf("bench_idle_workers: ListAreas beside idle lease polls (wait_s 30), %d calls each\n",
              calls);
  std::printf("%8s %8s %11s %9s %8s %8s\n", "polls", "refused", "median ms", "p99 ms", "threads",
              "RSS MB");
  for (const Row& r : rows) {
    std::printf("%8d %8d %11.3f %9.3f %8ld %8.1f\n", r.polls, r.refused, r.median_ms, r.p99_ms,
                r.threads, r.rss_kb / 1024.0);
  }
  return 0;
}
