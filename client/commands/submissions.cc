// gnbench submissions: leaderboard submissions, newest first.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "client/calls.h"
#include "client/commands/command.h"
#include "client/leaderboard_format.h"
#include "proto/gnbench.grpc.pb.h"

namespace gnbench::client {
namespace {

class Submissions : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    auto* submissions = app.add_subcommand("submissions", "leaderboard submissions, newest first");
    submissions->add_option("--suite", suite_, "only this suite's");
    submissions->add_option("--split", split_, "only this split's");
    submissions->add_option("--owner", owner_, "only this owner's");
    submissions->add_flag("--active", active_, "only the queued and running ones");
    return submissions;
  }
  int Run(const Connection& c) override {
    auto stub = proto::Leaderboard::NewStub(c.channel);
    grpc::ClientContext ctx;
    c.Prepare(ctx, 60);
    proto::ListSubmissionsRequest q;
    q.set_suite(suite_);
    q.set_split(split_);
    q.set_owner(owner_);
    q.set_active(active_);
    proto::ListSubmissionsResponse r;
    const grpc::Status s = stub->ListSubmissions(&ctx, q, &r);
    if (!s.ok()) return Fail(s);
    std::fputs(SubmissionsTable(r).c_str(), stdout);
    return 0;
  }

 private:
  std::string suite_, split_, owner_;
  bool active_ = false;
};

}  // namespace

std::unique_ptr<Command> SubmissionsCommand() { return std::make_unique<Submissions>(); }

}  // namespace gnbench::client
