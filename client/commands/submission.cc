// gnbench submission ID: where a submission stands, and its figures.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "client/calls.h"
#include "client/commands/command.h"
#include "client/leaderboard_format.h"
#include "proto/gnbench.grpc.pb.h"

namespace gnbench::client {
namespace {

class Submission : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    auto* submission = app.add_subcommand("submission", "where a submission stands, its figures");
    submission->add_option("ID", id_)->required();
    return submission;
  }
  int Run(const Connection& c) override {
    proto::GetSubmissionResponse r;
    if (const int rc = GetSubmission(c, id_, &r)) return rc;
    std::fputs(SubmissionText(r).c_str(), stdout);
    return 0;
  }

 private:
  std::string id_;
};

}  // namespace

std::unique_ptr<Command> SubmissionCommand() { return std::make_unique<Submission>(); }

}  // namespace gnbench::client
