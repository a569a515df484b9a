// gnbench-server: hosts the areas over gRPC (today the Areas service, standard health checking and
// server reflection). Prints "listening on HOST:PORT" once it serves; --port 0 picks a free port.
#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <memory>
#include <thread>

#include "server/service/areas_service.h"

namespace {
std::unique_ptr<grpc::Server> g_server;
void Stop(int) {
  // Shutdown from a signal handler is not safe in general; a detached thread does the work.
  std::thread([] {
    if (g_server) g_server->Shutdown();
  }).detach();
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gnbench-server: the gnbench benchmark server"};
  std::string host = "127.0.0.1";
  int port = 0;
  std::vector<std::string> maps;
  app.add_option("--host", host, "address to listen on (loopback by default)");
  app.add_option("--port", port, "port; 0 picks a free one and prints it")->check(CLI::Range(0, 65535));
  app.add_option("--maps", maps, "folder of area_X.yaml bundles (repeatable; the demo area is always there)");
  CLI11_PARSE(app, argc, argv);
  try {
    maps.push_back(GNBENCH_DEMO_MAPS_DIR);
    const gnbench::AreaRegistry areas(maps);
    gnbench::AreasService areas_service(areas);
    grpc::EnableDefaultHealthCheckService(true);
    grpc::reflection::InitProtoReflectionServerBuilderPlugin();
    grpc::ServerBuilder builder;
    int bound = 0;
    builder.AddListeningPort(host + ":" + std::to_string(port), grpc::InsecureServerCredentials(), &bound);
    builder.RegisterService(&areas_service);
    g_server = builder.BuildAndStart();
    if (!g_server || bound == 0) {
      std::fprintf(stderr, "gnbench-server: cannot listen on %s:%d\n", host.c_str(), port);
      return 2;
    }
    std::signal(SIGTERM, Stop);
    std::signal(SIGINT, Stop);
    std::printf("listening on %s:%d (%zu areas)\n", host.c_str(), bound, areas.Names().size());
    std::fflush(stdout);
    g_server->Wait();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gnbench-server: %s\n", e.what());
    return 2;
  }
  return 0;
}
