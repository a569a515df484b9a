// gnbench standings SUITE --split S: a suite split's ranked submissions.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "client/calls.h"
#include "client/commands/command.h"
#include "client/leaderboard_format.h"
#include "proto/gnbench.grpc.pb.h"

namespace gnbench::client {
namespace {

class Standings : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    auto* standings = app.add_subcommand("standings", "a suite split's ranked submissions");
    standings->add_option("SUITE", suite_)->required();
    standings->add_option("--split", split_, "the split (val, test)")->required();
    standings->add_option("--format", format_, "md, json or csv")
        ->check(CLI::IsMember({"md", "json", "csv"}));
    standings->add_option("-o,--output", out_, "write here instead of standard output");
    return standings;
  }
  int Run(const Connection& c) override {
    auto stub = proto::Leaderboard::NewStub(c.channel);
    grpc::ClientContext ctx;
    c.Prepare(ctx, 120);
    proto::StandingsRequest q;
    q.set_suite(suite_);
    q.set_split(split_);
    proto::StandingsResponse r;
    const grpc::Status s = stub->Standings(&ctx, q, &r);
    if (!s.ok()) return Fail(s);
    WriteOut(out_, StandingsText(r, format_));
    return 0;
  }

 private:
  std::string suite_, split_, format_ = "md", out_;
};

}  // namespace

std::unique_ptr<Command> StandingsCommand() { return std::make_unique<Standings>(); }

}  // namespace gnbench::client
