#pragma once
// Velocity-noise injection for data collection, as the paper's supplement: the executed command
// is the expert's plus z, with z <- 0.95 z + 0.05 n, n_p ~ N(0, 0.2), n_theta ~ N(0, 1)
// (standard deviations, m/s and rad/s), seeded; the expert's own command is the label.
#include <memory>
#include <random>

#include "server/eval/agent.h"

namespace gnbench {

class VelocityNoise {
 public:
  explicit VelocityNoise(unsigned long long seed, double sigma_linear = 0.2, double sigma_angular = 1.0);
  // Advances z one step and returns it.
  std::pair<double, double> Next();
  std::pair<double, double> z() const { return {zp_, zt_}; }

 private:
  std::mt19937_64 rng_;
  std::normal_distribution<double> np_, nt_;
  double zp_ = 0.0, zt_ = 0.0;
};

// Wraps an agent: its command becomes the label, the executed command carries the noise.
class NoisyAgent : public Agent {
 public:
  explicit NoisyAgent(std::unique_ptr<Agent> inner) : inner_(std::move(inner)) {}
  std::string name() const override { return inner_->name() + "+noise"; }
  AgentNeeds needs() const override { return inner_->needs(); }
  void Reset(const EpisodeContext& context) override;
  Action Act(const Observation& observation) override;
  std::optional<bool> consistent_path_exists() const override { return inner_->consistent_path_exists(); }

 private:
  std::unique_ptr<Agent> inner_;
  std::unique_ptr<VelocityNoise> noise_;
};

}  // namespace gnbench
