// gnbench run: submit, watch and report; exit 1 below --min-success.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "client/calls.h"
#include "client/commands/command.h"
#include "client/formatting.h"
#include "client/leaderboard_format.h"
#include "client/spec_flags.h"
#include "proto/gnbench.grpc.pb.h"

namespace gnbench::client {
namespace {

class RunJob : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    cmd_ = app.add_subcommand("run", "submit, watch and report; exit 1 below --min-success");
    flags_.Add(cmd_);
    cmd_->add_option("--format", format_, "md, json or csv")
        ->check(CLI::IsMember({"md", "json", "csv"}));
    cmd_->add_option("-o,--output", out_, "write the report here instead of standard output");
    cmd_->add_option("--min-success", min_success_,
                     "fail (exit 1) when the success rate is below this fraction")
        ->check(CLI::Range(0.0, 1.0));
    cmd_->add_option("--junit", junit_, "write a JUnit XML file (one test case per episode)");
    return cmd_;
  }
  int Run(const Connection& c) override {
    std::string id;
    if (const int rc = SubmitFlags(c, flags_, cmd_, &id)) return rc;
    std::fprintf(stderr, "gnbench: job %s submitted\n", id.c_str());
    if (const int rc = Watch(c, id)) return rc;
    proto::JobReport r;
    if (flags_.is_entry()) {
      // The submission's report: on a hidden split only its aggregate cells.
      proto::GetSubmissionResponse g;
      if (const int rc = GetSubmission(c, id, &g)) return rc;
      r = g.report();
      if (r.markdown().empty()) r.set_markdown(SubmissionText(g));
    } else if (const int rc = Report(c, id, &r)) {
      return rc;
    }
    WriteOut(out_, Rendering(r, format_));
    if (!junit_.empty()) WriteOut(junit_, JUnitXml(r));
    return Gate(id, r);
  }

 private:
  // 1 when the success rate is below --min-success.
  int Gate(const std::string& id, const proto::JobReport& r) const {
    const double rate = r.success().attempts()
                            ? static_cast<double>(r.success().successes()) / r.success().attempts()
                            : 0.0;
    std::fprintf(stderr, "gnbench: %s: success %d/%d = %.1f%%\n", id.c_str(),
                 r.success().successes(), r.success().attempts(), 100.0 * rate);
    if (min_success_ >= 0 && rate < min_success_) {
      std::fprintf(stderr, "gnbench: success rate %.1f%% is below --min-success %.1f%%\n",
                   100.0 * rate, 100.0 * min_success_);
      return 1;
    }
    return 0;
  }
  CLI::App* cmd_ = nullptr;
  SpecFlags flags_;
  std::string format_ = "md", out_, junit_;
  double min_success_ = -1;
};

}  // namespace

std::unique_ptr<Command> RunCommand() { return std::make_unique<RunJob>(); }

}  // namespace gnbench::client
