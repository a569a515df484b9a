#include "server/nav/gtl_agent.h"

namespace gnbench {

GtlAgent::GtlAgent(const BehaviorNets& nets) : executor_(nets) {}

AgentNeeds GtlAgent::needs() const {
  AgentNeeds n;
  n.depth = true;
  n.node = true;
  n.depth_width = executor_.config().width;
  n.depth_height = executor_.config().height;
  return n;
}

void GtlAgent::Reset(const EpisodeContext& context) {
  plan_ = context.plan;
  plan_index_.assign(context.area->topo.nodes.size(), -1);
  for (size_t i = 0; i < plan_->nodes.size(); ++i)
    plan_index_[plan_->nodes[i]] = static_cast<int>(i);
  last_index_ = 0;
  executor_.Reset();
}

Action GtlAgent::Act(const Observation& o) {
  Action a;
  if (o.node >= 0 && plan_index_[o.node] >= 0)
    last_index_ = plan_index_[o.node];  // off the plan: keep the last
  if (last_index_ + 1 >= static_cast<int>(plan_->nodes.size())) return a;  // at the goal: stop
  a.behavior = static_cast<int>(plan_->behaviors[last_index_]);
  executor_.Push(*o.depth);
  const auto c = executor_.Run(a.behavior);
  a.v = c.v;
  a.w = c.w;
  return a;
}

}  // namespace gnbench
