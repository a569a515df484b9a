#pragma once
// The paper's two learned baselines in C++ (scripts/nn/gnbench_nn.py PhaseNet and BehavRNN), one
// frame at a time:
//   phasenet  CNN encoder per frame + one-hot behaviour -> 2-layer LSTM -> fc -> the phase logit
//             (sigmoid: the behaviour's progress, 0 .. 1); Reset() when a behaviour starts.
//   behavrnn  EncodePlan() runs a 2-layer LSTM over the plan's behaviours (one-hot) and starts the
//             frame LSTM from its final state; each Step gives the logits of the 5 behaviours.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "server/area/topo_map.h"
#include "server/nn/behavior_net.h"

namespace gnbench {

class SequenceNet {
 public:
  // Throws std::runtime_error naming the file and tensor when the file does not fit.
  static std::unique_ptr<SequenceNet> Load(const std::string& path);
  const std::string& kind() const { return kind_; }  // "phasenet" or "behavrnn"
  const NetConfig& config() const { return config_; }
  const nlohmann::json& meta() const { return meta_; }
  void Reset();
  // behavrnn: encodes the plan (behaviours, in order) and starts the frame LSTM from it.
  void EncodePlan(const std::vector<int>& behaviors);
  // One frame (1 channel, values depth / 3.5). phasenet: `behavior` is the one being run, the
  // output its phase logit (size 1); behavrnn: `behavior` is ignored, the output 5 logits.
  Eigen::VectorXf Step(const FeatureMap& frame, int behavior = -1);

 private:
  std::string kind_;
  NetConfig config_;
  nlohmann::json meta_;
  std::shared_ptr<const Cnn> cnn_;
  std::shared_ptr<const Linear> fc_;
  std::optional<LstmStack> lstm_, plan_lstm_;
};

}  // namespace gnbench
