#include "server/agents/noisy_agent.h"

namespace gnbench {

VelocityNoise::VelocityNoise(unsigned long long seed, double sigma_linear, double sigma_angular)
    : rng_(seed), np_(0.0, sigma_linear), nt_(0.0, sigma_angular) {}

std::pair<double, double> VelocityNoise::Next() {
  const double n_p = np_(rng_);
  const double n_t = nt_(rng_);
  zp_ = 0.95 * zp_ + 0.05 * n_p;
  zt_ = 0.95 * zt_ + 0.05 * n_t;
  return {zp_, zt_};
}

unsigned long long NoiseSeed(unsigned episode_seed) { return 0x9e3779b97f4a7c15ULL ^ episode_seed; }

void NoisyAgent::Reset(const EpisodeContext& context) {
  inner_->Reset(context);
  noise_ = std::make_unique<VelocityNoise>(NoiseSeed(context.seed));
  labels_.clear();
}

Action NoisyAgent::Act(const Observation& observation) {
  Action a = inner_->Act(observation);
  labels_.push_back({a.v, a.w});
  const auto [zp, zt] = noise_->Next();
  a.v += zp;
  a.w += zt;
  return a;
}

std::optional<bool> NoisyAgent::consistent_path_exists() const {
  const auto* f = dynamic_cast<const PlanFeasibility*>(inner_.get());
  return f ? f->consistent_path_exists() : std::nullopt;
}

}  // namespace gnbench
