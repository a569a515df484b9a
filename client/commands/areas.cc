// gnbench areas: the hosted areas, a line each.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "client/commands/command.h"
#include "proto/gnbench.grpc.pb.h"

namespace gnbench::client {
namespace {

class Areas : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    return app.add_subcommand("areas", "list the hosted areas");
  }
  int Run(const Connection& c) override {
    auto stub = proto::Areas::NewStub(c.channel);
    grpc::ClientContext ctx;
    c.Prepare(ctx, 60);
    proto::ListAreasResponse r;
    const grpc::Status s = stub->ListAreas(&ctx, {}, &r);
    if (!s.ok()) return Fail(s);
    std::printf("%-12s %6s %6s %6s %14s\n", "area", "nodes", "edges", "rooms", "size (m)");
    for (const auto& a : r.areas()) {
      std::printf("%-12s %6d %6d %6d %6.1f x %5.1f\n", a.name().c_str(), a.nodes(), a.edges(),
                  a.rooms(), a.width_m(), a.height_m());
    }
    return 0;
  }
};

}  // namespace

std::unique_ptr<Command> AreasCommand() { return std::make_unique<Areas>(); }

}  // namespace gnbench::client
