#include "server/agents/relabel_agent.h"

#include <stdexcept>

namespace gnbench {

RelabelAgent::RelabelAgent(std::unique_ptr<ExpertAgent> expert, std::unique_ptr<Agent> learner,
                           const RelabelOptions& options)
    : expert_(std::move(expert)), learner_(std::move(learner)), options_(options) {
  if (!expert_ || !learner_) throw std::invalid_argument("relabel: needs an expert and a learner");
  if (!(options_.learner_share >= 0.0 && options_.learner_share <= 1.0)) {
    throw std::invalid_argument("relabel: learner share must be within [0, 1]");
  }
  if (options_.block_steps < 1)
    throw std::invalid_argument("relabel: block steps must be at least 1");
}

AgentNeeds RelabelAgent::needs() const {
  const AgentNeeds e = expert_->needs(), l = learner_->needs();
  AgentNeeds n;
  n.depth = e.depth || l.depth;
  n.pose = e.pose || l.pose;
  n.node = e.node || l.node;
  n.depth_width = l.depth_width;
  n.depth_height = l.depth_height;
  return n;
}

void RelabelAgent::Reset(const EpisodeContext& context) {
  expert_->Reset(context);
  learner_->Reset(context);
  // The same noise as NoisyAgent's for this seed: with a learner share of 0 the episode is the
  // plain data collection's.
  noise_ = std::make_unique<VelocityNoise>(NoiseSeed(context.seed));
  rng_.seed(0x5851f42d4c957f2dULL ^ context.seed);
  learner_drives_ = false;
  driven_.clear();
  labels_.clear();
}

Action RelabelAgent::Act(const Observation& observation) {
  if (observation.step % options_.block_steps == 0) {
    learner_drives_ =
        std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < options_.learner_share;
  }
  const Action e = expert_->Act(observation);
  Observation lo = observation;
  if (!learner_->needs().pose) lo.pose.reset();  // the learner sees only what it asked for
  if (!learner_->needs().node) lo.node = -1;
  if (!learner_->needs().depth) lo.depth = nullptr;
  Action l = learner_->Act(lo);
  const auto [zp, zt] = noise_->Next();
  Action a;
  if (learner_drives_) {
    a.v = l.v;
    a.w = l.w;
  } else {
    a.v = e.v + zp;
    a.w = e.w + zt;
  }
  driven_.push_back(learner_drives_);
  a.behavior = l.behavior;
  labels_.push_back({e.v, e.w});
  return a;
}

}  // namespace gnbench
