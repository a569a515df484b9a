#pragma once
// Relabelling data collection (DAgger, Ross et al. 2011): a learner drives the robot for part of
// each episode and the expert labels every frame with the command it would give in the state the
// robot is actually in, so that the data covers the states the learner's own mistakes lead to.
// The episode is cut into blocks of `block_steps` steps; each block is driven by the learner with
// probability `learner_share`, else by the expert with the paper's velocity noise (what plain data
// collection executes). Both agents see every step, so the learner's depth stack and LSTM state
// and the expert's progress along its path stay current whoever drives (its tracker moves on past
// every path segment whose end the robot has passed, so it leads on from where the learner took
// the robot). Seeded per episode.
#include <memory>
#include <random>
#include <vector>

#include "server/agents/noisy_agent.h"
#include "server/eval/agent.h"
#include "server/expert/expert_agent.h"

namespace gnbench {

struct RelabelOptions {
  double learner_share = 0.5;
  int block_steps = 10;  // 2 s at 5 Hz
};

class RelabelAgent : public LabellingAgent {
 public:
  RelabelAgent(std::unique_ptr<ExpertAgent> expert, std::unique_ptr<Agent> learner,
               const RelabelOptions& options);
  std::string name() const override { return "relabel(" + learner_->name() + ")"; }
  AgentNeeds needs() const override;
  void Reset(const EpisodeContext& context) override;
  // The executed command is the block's driver's; the label is the expert's, noise-free; the
  // behaviour is the learner's.
  Action Act(const Observation& observation) override;
  std::optional<bool> consistent_path_exists() const override {
    return expert_->consistent_path_exists();
  }
  // Per step of the last episode: whether the learner drove it.
  const std::vector<bool>& driven() const { return driven_; }

 private:
  std::unique_ptr<ExpertAgent> expert_;
  std::unique_ptr<Agent> learner_;
  RelabelOptions options_;
  std::unique_ptr<VelocityNoise> noise_;
  std::mt19937_64 rng_;
  bool learner_drives_ = false;
  std::vector<bool> driven_;
};

}  // namespace gnbench
