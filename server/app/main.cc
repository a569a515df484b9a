// gnbench-server: hosts the areas and runs benchmark jobs over gRPC: the Areas, Benchmark and
// RemoteAgent services, the Workers service for gnbench-worker (--executor slurm, --worker-tokens),
// standard health checking and server reflection. Prints
// "listening on HOST:PORT (N areas)" once it serves; --port 0 picks a free port. One log line per
// job event goes to stderr. The parts and their order: server/app/server.h.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <mutex>
#include <thread>

#include "server/agents/builtin.h"
#include "server/app/server.h"
#include "server/app/server_options.h"

namespace {
gnbench::Server* g_server = nullptr;
void Stop(int) {
  // Shutdown from a signal handler is not safe in general; a detached thread does the work.
  std::thread([] {
    if (g_server) g_server->Shutdown();
  }).detach();
}

void Log(const std::string& line) {
  static std::mutex mu;
  std::lock_guard<std::mutex> lock(mu);
  char ts[32];
  const std::time_t t = std::time(nullptr);
  std::strftime(ts, sizeof ts, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  std::fprintf(stderr, "%s gnbench-server: %s\n", ts, line.c_str());
  std::fflush(stderr);
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gnbench-server: the gnbench benchmark server"};
  gnbench::ServerOptions options;
  options.models = gnbench::DefaultModelsDir();
  options.suites_dir = GNBENCH_SUITES_DIR;
  gnbench::AddServerFlags(app, options);
  CLI11_PARSE(app, argc, argv);
  options.maps.push_back(GNBENCH_DEMO_MAPS_DIR);  // the demo area is always there
  try {
    std::unique_ptr<gnbench::Server> server = gnbench::Server::Create(options, Log);
    server->Start();
    g_server = server.get();
    std::signal(SIGTERM, Stop);
    std::signal(SIGINT, Stop);
    std::printf("%s\n", server->ListeningLine().c_str());
    std::fflush(stdout);
    server->Wait();
    g_server = nullptr;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gnbench-server: %s\n", e.what());
    return 2;
  }
  return 0;
}
