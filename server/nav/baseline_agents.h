#pragma once
// The paper's learned baselines (Sec. VI-B), both driving the trained behaviour networks:
//   phasenet  runs the plan's behaviours in order; an LSTM predicts the progress (phase) of the
//             one being run from the depth frames and the agent moves on to the next plan
//             behaviour once the phase reaches the threshold chosen on the validation area (the
//             weight file's meta.switch_at); the LSTM restarts with each behaviour.
//   behavrnn  a sequence-to-sequence model that has read the plan's behaviour sequence picks the
//             behaviour of every step from the frames (the most probable of its five logits).
// Both use only the depth images and the plan.
#include <memory>
#include <string>

#include "server/eval/agent.h"
#include "server/nav/behavior_executor.h"
#include "server/nn/sequence_net.h"

namespace gnbench {

class PhaseNetAgent final : public Agent {
 public:
  PhaseNetAgent(const BehaviorNets& nets, const SequenceNet& phasenet);
  std::string name() const override { return "phasenet"; }
  AgentNeeds needs() const override;
  void Reset(const EpisodeContext& context) override;
  Action Act(const Observation& observation) override;
  double switch_at() const { return switch_at_; }

 private:
  BehaviorExecutor executor_;
  std::unique_ptr<SequenceNet> net_;
  double switch_at_;
  const Plan* plan_ = nullptr;
  int index_ = 0;
};

class BehavRnnAgent final : public Agent {
 public:
  BehavRnnAgent(const BehaviorNets& nets, const SequenceNet& behavrnn);
  std::string name() const override { return "behavrnn"; }
  AgentNeeds needs() const override;
  void Reset(const EpisodeContext& context) override;
  Action Act(const Observation& observation) override;

 private:
  BehaviorExecutor executor_;
  std::unique_ptr<SequenceNet> net_;
};

}  // namespace gnbench
