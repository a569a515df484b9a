#pragma once
// GTL (the paper's ground-truth localisation baseline): the node from the annotator, the
// behaviour of the plan edge leaving the last node of the plan reached, and the velocities from
// that behaviour's learned network (a depth stack kept per episode; an LSTM's state reset when
// its behaviour starts), capped like the robot.
#include <deque>
#include <memory>
#include <string>

#include "server/eval/agent.h"
#include "server/nn/behavior_net.h"

namespace gnbench {

// The five networks of one profile (models/compact by default).
struct BehaviorNets {
  std::shared_ptr<BehaviorNet> nets[kNumBehaviors];
  // Loads DIR/{cf,fd,tl,tr,s}.gnw; throws naming the missing or bad file.
  static BehaviorNets Load(const std::string& dir);
};

class GtlAgent final : public Agent {
 public:
  explicit GtlAgent(const BehaviorNets& nets);
  std::string name() const override { return "gtl"; }
  AgentNeeds needs() const override;
  void Reset(const EpisodeContext& context) override;
  Action Act(const Observation& observation) override;

 private:
  std::unique_ptr<BehaviorNet> nets_[kNumBehaviors];  // own copies: an LSTM keeps state
  NetConfig config_;
  const Plan* plan_ = nullptr;
  std::vector<int> plan_index_;  // node -> index in the plan (-1)
  int last_index_ = 0;
  int behavior_ = -1;
  std::deque<FeatureMap> frames_;  // newest last
};

// The models directory: $GNBENCH_MODELS when set, else the repository's models/compact.
std::string DefaultModelsDir();
// Registers "gtl" with MakeAgent (networks loaded once, shared by every agent made).
void RegisterNavAgents();

}  // namespace gnbench
