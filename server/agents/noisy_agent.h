#pragma once
// Data-collection agents: they execute one command and keep another, noise-free, as each step's
// label (what the behaviour networks learn). NoisyAgent is the paper's velocity-noise injection
// (its supplement): the executed command is the inner agent's plus z, with
// z <- 0.95 z + 0.05 n, n_p ~ N(0, 0.2), n_theta ~ N(0, 1) (standard deviations, m/s and rad/s),
// seeded per episode; the inner agent's own command is the label.
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "server/eval/agent.h"
#include "server/sim/robot.h"

namespace gnbench {

class VelocityNoise {
 public:
  explicit VelocityNoise(unsigned long long seed, double sigma_linear = 0.2,
                         double sigma_angular = 1.0);
  // Advances z one step and returns it.
  std::pair<double, double> Next();
  std::pair<double, double> z() const { return {zp_, zt_}; }

 private:
  std::mt19937_64 rng_;
  std::normal_distribution<double> np_, nt_;
  double zp_ = 0.0, zt_ = 0.0;
};

// The seed of the velocity noise of an episode seeded `episode_seed` (NoisyAgent and
// RelabelAgent draw the same noise for the same episode).
unsigned long long NoiseSeed(unsigned episode_seed);

// An agent that keeps a label per step of its last episode, and passes on the finding of the agent
// whose commands are the labels when that agent decides plan feasibility (the expert).
class LabellingAgent : public Agent, public PlanFeasibility {
 public:
  // Per step of the last episode: the noise-free command.
  const std::vector<Command>& labels() const { return labels_; }

 protected:
  std::vector<Command> labels_;
};

// Wraps an agent: its command becomes the label, the executed command carries the noise.
class NoisyAgent : public LabellingAgent {
 public:
  explicit NoisyAgent(std::unique_ptr<Agent> inner) : inner_(std::move(inner)) {}
  std::string name() const override { return inner_->name() + "+noise"; }
  AgentNeeds needs() const override { return inner_->needs(); }
  void Reset(const EpisodeContext& context) override;
  Action Act(const Observation& observation) override;
  std::optional<bool> consistent_path_exists() const override;

 private:
  std::unique_ptr<Agent> inner_;
  std::unique_ptr<VelocityNoise> noise_;
};

}  // namespace gnbench
