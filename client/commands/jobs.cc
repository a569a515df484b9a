// gnbench jobs: the jobs, newest first.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "client/calls.h"
#include "client/commands/command.h"
#include "client/formatting.h"
#include "proto/gnbench.grpc.pb.h"

namespace gnbench::client {
namespace {

class Jobs : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    auto* jobs = app.add_subcommand("jobs", "list jobs, newest first");
    jobs->add_option("--owner", owner_, "only this owner's");
    return jobs;
  }
  int Run(const Connection& c) override {
    auto stub = proto::Benchmark::NewStub(c.channel);
    grpc::ClientContext ctx;
    c.Prepare(ctx, 60);
    proto::ListJobsRequest q;
    q.set_owner(owner_);
    proto::ListJobsResponse r;
    const grpc::Status s = stub->ListJobs(&ctx, q, &r);
    if (!s.ok()) return Fail(s);
    std::fputs(JobsTable(r).c_str(), stdout);
    return 0;
  }

 private:
  std::string owner_;
};

}  // namespace

std::unique_ptr<Command> JobsCommand() { return std::make_unique<Jobs>(); }

}  // namespace gnbench::client
