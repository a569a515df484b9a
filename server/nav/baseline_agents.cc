#include "server/nav/baseline_agents.h"

#include <cmath>
#include <stdexcept>

namespace gnbench {
namespace {

void CheckSizes(const SequenceNet& s, const BehaviorExecutor& e) {
  if (s.config().width != e.config().width || s.config().height != e.config().height) {
    throw std::invalid_argument(
        s.kind() + ": takes " + std::to_string(s.config().width) + "x" +
        std::to_string(s.config().height) + " frames, the behaviour networks " +
        std::to_string(e.config().width) + "x" + std::to_string(e.config().height));
  }
}

AgentNeeds DepthOnly(const BehaviorExecutor& e) {
  AgentNeeds n;
  n.depth = true;
  n.depth_width = e.config().width;
  n.depth_height = e.config().height;
  return n;
}

}  // namespace

PhaseNetAgent::PhaseNetAgent(const BehaviorNets& nets, const SequenceNet& phasenet)
    : executor_(nets), net_(std::make_unique<SequenceNet>(phasenet)) {
  if (net_->kind() != "phasenet")
    throw std::invalid_argument("phasenet agent: the network is a " + net_->kind());
  CheckSizes(*net_, executor_);
  switch_at_ = net_->meta().value("switch_at", 0.9);
  if (!(switch_at_ > 0.0 && switch_at_ <= 1.0))
    throw std::invalid_argument("phasenet: meta.switch_at out of (0, 1]");
}

AgentNeeds PhaseNetAgent::needs() const { return DepthOnly(executor_); }

void PhaseNetAgent::Reset(const EpisodeContext& context) {
  plan_ = context.plan;
  index_ = 0;
  net_->Reset();
  executor_.Reset();
}

Action PhaseNetAgent::Act(const Observation& o) {
  executor_.Push(*o.depth);
  const int last = static_cast<int>(plan_->behaviors.size()) - 1;
  const double phase =
      1.0 / (1.0 + std::exp(-net_->Step(executor_.frame(),
                                        static_cast<int>(plan_->behaviors[index_]))[0]));
  if (phase >= switch_at_ && index_ < last) {
    ++index_;  // the next behaviour starts with this frame
    net_->Reset();
    net_->Step(executor_.frame(), static_cast<int>(plan_->behaviors[index_]));
  }
  Action a;
  a.behavior = static_cast<int>(plan_->behaviors[index_]);
  const auto c = executor_.Run(a.behavior);
  a.v = c.v;
  a.w = c.w;
  return a;
}

BehavRnnAgent::BehavRnnAgent(const BehaviorNets& nets, const SequenceNet& behavrnn)
    : executor_(nets), net_(std::make_unique<SequenceNet>(behavrnn)) {
  if (net_->kind() != "behavrnn")
    throw std::invalid_argument("behavrnn agent: the network is a " + net_->kind());
  CheckSizes(*net_, executor_);
}

AgentNeeds BehavRnnAgent::needs() const { return DepthOnly(executor_); }

void BehavRnnAgent::Reset(const EpisodeContext& context) {
  std::vector<int> plan;
  for (Behavior b : context.plan->behaviors) plan.push_back(static_cast<int>(b));
  net_->EncodePlan(plan);
  executor_.Reset();
}

Action BehavRnnAgent::Act(const Observation& o) {
  executor_.Push(*o.depth);
  Eigen::Index best = 0;
  net_->Step(executor_.frame()).maxCoeff(&best);
  Action a;
  a.behavior = static_cast<int>(best);
  const auto c = executor_.Run(a.behavior);
  a.v = c.v;
  a.w = c.w;
  return a;
}

}  // namespace gnbench
