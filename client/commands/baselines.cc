// gnbench baselines SUITE --split S: the operator's seeding, the six built-in agents submitted.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "client/calls.h"
#include "client/commands/command.h"
#include "proto/gnbench.grpc.pb.h"

namespace gnbench::client {
namespace {

class Baselines : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    auto* baselines = app.add_subcommand(
        "baselines", "the operator's seeding: submit the six built-in agents to a suite split");
    baselines->add_option("SUITE", suite_)->required();
    baselines->add_option("--split", split_, "the split (val, test)")->required();
    return baselines;
  }
  int Run(const Connection& c) override {
    // The server's built-in agents (server/agents/builtin.h), named as the paper's tables.
    const std::pair<const char*, const char*> kBaselines[] = {
        {"expert", "Expert (privileged)"}, {"gtl", "GTL"},           {"graphnav", "GraphNav"},
        {"graphnav_pf", "GraphNavPF"},     {"phasenet", "PhaseNet"}, {"behavrnn", "BehavRNN"}};
    for (const auto& [agent, label] : kBaselines) {
      proto::SubmitEntryRequest q;
      q.set_suite(suite_);
      q.set_split(split_);
      q.set_agent(agent);
      q.mutable_entry()->set_name(label);
      q.mutable_entry()->set_description(std::string("gnbench's built-in ") + agent +
                                         " with the server's models");
      std::string id;
      if (const int rc = SubmitEntry(c, q, "", &id)) return rc;
      std::printf("%s %s\n", id.c_str(), agent);
    }
    return 0;
  }

 private:
  std::string suite_, split_;
};

}  // namespace

std::unique_ptr<Command> BaselinesCommand() { return std::make_unique<Baselines>(); }

}  // namespace gnbench::client
