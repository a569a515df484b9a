// gnbench submit: a job (or, with --suite, a leaderboard entry); prints its id.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "client/calls.h"
#include "client/commands/command.h"
#include "client/spec_flags.h"
#include "proto/gnbench.grpc.pb.h"

namespace gnbench::client {
namespace {

class SubmitJob : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    cmd_ = app.add_subcommand("submit", "submit a job; prints its id");
    flags_.Add(cmd_);
    return cmd_;
  }
  int Run(const Connection& c) override {
    std::string id;
    if (const int rc = SubmitFlags(c, flags_, cmd_, &id)) return rc;
    std::printf("%s\n", id.c_str());
    return 0;
  }

 private:
  CLI::App* cmd_ = nullptr;
  SpecFlags flags_;
};

}  // namespace

std::unique_ptr<Command> SubmitCommand() { return std::make_unique<SubmitJob>(); }

}  // namespace gnbench::client
