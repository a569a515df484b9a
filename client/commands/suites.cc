// gnbench suites: the server's benchmark suites and their splits.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "client/calls.h"
#include "client/commands/command.h"
#include "client/leaderboard_format.h"
#include "proto/gnbench.grpc.pb.h"

namespace gnbench::client {
namespace {

class Suites : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    return app.add_subcommand("suites", "the server's benchmark suites and their splits");
  }
  int Run(const Connection& c) override {
    auto stub = proto::Leaderboard::NewStub(c.channel);
    grpc::ClientContext ctx;
    c.Prepare(ctx, 60);
    proto::ListSuitesResponse r;
    const grpc::Status s = stub->ListSuites(&ctx, {}, &r);
    if (!s.ok()) return Fail(s);
    std::fputs(SuitesTable(r).c_str(), stdout);
    return 0;
  }
};

}  // namespace

std::unique_ptr<Command> SuitesCommand() { return std::make_unique<Suites>(); }

}  // namespace gnbench::client
