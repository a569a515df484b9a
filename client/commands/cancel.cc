// gnbench cancel JOB: cancels a queued or running job (its owner only).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "client/calls.h"
#include "client/commands/command.h"
#include "proto/gnbench.grpc.pb.h"

namespace gnbench::client {
namespace {

class Cancel : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    auto* cancel = app.add_subcommand("cancel", "cancel a queued or running job (its owner only)");
    cancel->add_option("JOB", job_)->required();
    return cancel;
  }
  int Run(const Connection& c) override {
    auto stub = proto::Benchmark::NewStub(c.channel);
    grpc::ClientContext ctx;
    c.Prepare(ctx, 60);
    proto::CancelRequest q;
    q.set_job(job_);
    proto::CancelResponse r;
    const grpc::Status s = stub->Cancel(&ctx, q, &r);
    if (!s.ok()) return Fail(s);
    std::printf("%s cancelled (%d/%d episodes done)\n", r.job().id().c_str(), r.job().done(),
                r.job().total());
    return 0;
  }

 private:
  std::string job_;
};

}  // namespace

std::unique_ptr<Command> CancelCommand() { return std::make_unique<Cancel>(); }

}  // namespace gnbench::client
