// gnbench watch JOB: follows a job to its end.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "client/calls.h"
#include "client/commands/command.h"
#include "proto/gnbench.grpc.pb.h"

namespace gnbench::client {
namespace {

class WatchJob : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    auto* watch = app.add_subcommand(
        "watch", "follow a job: progress bar with ETA on a terminal, lines otherwise");
    watch->add_option("JOB", job_)->required();
    return watch;
  }
  int Run(const Connection& c) override { return Watch(c, job_); }

 private:
  std::string job_;
};

}  // namespace

std::unique_ptr<Command> WatchCommand() { return std::make_unique<WatchJob>(); }

}  // namespace gnbench::client
