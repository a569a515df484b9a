#include "server/nav/gtl_agent.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <mutex>

#include "server/eval/suite.h"

namespace gnbench {

BehaviorNets BehaviorNets::Load(const std::string& dir) {
  static const char* names[kNumBehaviors] = {"cf", "fd", "tl", "tr", "s"};
  BehaviorNets n;
  for (int b = 0; b < kNumBehaviors; ++b) {
    n.nets[b] = BehaviorNet::Load(dir + "/" + names[b] + ".gnw");
    if (n.nets[b]->name() != names[b]) {
      throw std::runtime_error(dir + "/" + names[b] + ".gnw: network: '" + n.nets[b]->name() + "', expected '" + names[b] + "'");
    }
  }
  const NetConfig& c = n.nets[0]->config();
  for (int b = 1; b < kNumBehaviors; ++b) {
    const NetConfig& o = n.nets[b]->config();
    if (o.width != c.width || o.height != c.height) throw std::runtime_error(dir + ": the networks take different image sizes");
  }
  return n;
}

GtlAgent::GtlAgent(const BehaviorNets& nets) {
  for (int b = 0; b < kNumBehaviors; ++b) nets_[b] = std::make_unique<BehaviorNet>(*nets.nets[b]);
  config_ = nets_[0]->config();
}

AgentNeeds GtlAgent::needs() const {
  AgentNeeds n;
  n.depth = true;
  n.node = true;
  n.depth_width = config_.width;
  n.depth_height = config_.height;
  return n;
}

void GtlAgent::Reset(const EpisodeContext& context) {
  plan_ = context.plan;
  plan_index_.assign(context.area->topo.nodes.size(), -1);
  for (size_t i = 0; i < plan_->nodes.size(); ++i) plan_index_[plan_->nodes[i]] = static_cast<int>(i);
  last_index_ = 0;
  behavior_ = -1;
  frames_.clear();
}

Action GtlAgent::Act(const Observation& o) {
  Action a;
  if (o.node >= 0 && plan_index_[o.node] >= 0) last_index_ = plan_index_[o.node];  // off the plan: keep the last
  if (last_index_ + 1 >= static_cast<int>(plan_->nodes.size())) return a;  // at the goal: stop
  const int behavior = static_cast<int>(plan_->behaviors[last_index_]);
  a.behavior = behavior;
  FeatureMap f;
  f.channels = 1;
  f.height = o.depth->height;
  f.width = o.depth->width;
  f.data.resize(1, static_cast<Eigen::Index>(f.height) * f.width);
  // In millimetres first, as the dataset stores depth.
  for (int i = 0; i < f.height * f.width; ++i) f.data(0, i) = NormaliseDepth(std::round(o.depth->depth[i] * 1000.0f) / 1000.0f);
  const int stack = config_.stack;
  if (frames_.empty()) {
    frames_.assign(stack, f);  // the first frame repeated, as the training stacks start
  } else {
    frames_.push_back(f);
    while (static_cast<int>(frames_.size()) > stack) frames_.pop_front();
  }
  BehaviorNet& net = *nets_[behavior];
  Eigen::Vector2f vw;
  if (net.recurrent()) {
    if (behavior != behavior_) net.Reset();
    vw = net.Step(f);
  } else {
    FeatureMap x;
    x.channels = stack;
    x.height = f.height;
    x.width = f.width;
    x.data.resize(stack, static_cast<Eigen::Index>(f.height) * f.width);
    for (int c = 0; c < stack; ++c) x.data.row(c) = frames_[c].data.row(0);
    vw = net.Forward(x);
  }
  behavior_ = behavior;
  a.v = std::clamp(static_cast<double>(vw[0]), -0.5, 0.5);
  a.w = std::clamp(static_cast<double>(vw[1]), -1.5, 1.5);
  return a;
}

std::string DefaultModelsDir() {
  if (const char* m = std::getenv("GNBENCH_MODELS")) return m;
  return GNBENCH_MODELS_DIR;
}

void RegisterNavAgents() {
  RegisterAgent("gtl", [] {
    static std::mutex mu;
    static std::shared_ptr<const BehaviorNets> nets;
    std::lock_guard<std::mutex> lock(mu);
    if (!nets) nets = std::make_shared<const BehaviorNets>(BehaviorNets::Load(DefaultModelsDir()));
    return std::make_unique<GtlAgent>(*nets);
  });
}

}  // namespace gnbench
