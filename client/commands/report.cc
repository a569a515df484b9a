// gnbench report JOB: a finished job's report as Markdown, JSON or CSV.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "client/calls.h"
#include "client/commands/command.h"
#include "proto/gnbench.grpc.pb.h"

namespace gnbench::client {
namespace {

class ReportJob : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    auto* report = app.add_subcommand("report", "a finished job's report");
    report->add_option("JOB", job_)->required();
    report->add_option("--format", format_, "md, json or csv")
        ->check(CLI::IsMember({"md", "json", "csv"}));
    report->add_option("-o,--output", out_, "write here instead of standard output");
    return report;
  }
  int Run(const Connection& c) override {
    proto::JobReport r;
    if (const int rc = Report(c, job_, &r)) return rc;
    WriteOut(out_, Rendering(r, format_));
    return 0;
  }

 private:
  std::string job_, format_ = "md", out_;
};

}  // namespace

std::unique_ptr<Command> ReportCommand() { return std::make_unique<ReportJob>(); }

}  // namespace gnbench::client
