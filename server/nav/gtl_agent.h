#pragma once
// GTL (the paper's ground-truth localisation baseline): the node from the annotator, the
// behaviour of the plan edge leaving the last node of the plan reached, and the velocities from
// that behaviour's learned network (a depth stack kept per episode; an LSTM's state reset when
// its behaviour starts), capped like the robot.
#include <string>
#include <vector>

#include "server/eval/agent.h"
#include "server/nav/behavior_executor.h"

namespace gnbench {

class GtlAgent final : public Agent {
 public:
  explicit GtlAgent(const BehaviorNets& nets);
  std::string name() const override { return "gtl"; }
  AgentNeeds needs() const override;
  void Reset(const EpisodeContext& context) override;
  Action Act(const Observation& observation) override;

 private:
  BehaviorExecutor executor_;
  const Plan* plan_ = nullptr;
  std::vector<int> plan_index_;  // node -> index in the plan (-1)
  int last_index_ = 0;
};

}  // namespace gnbench
