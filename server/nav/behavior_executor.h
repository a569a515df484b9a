#pragma once
// What every learned agent shares once it has chosen a behaviour: the five behaviour networks of
// a profile, the episode's depth history (normalised as the networks take it), an LSTM's state
// reset when its behaviour starts and kept within the length of the windows it learnt from, and
// the command capped like the robot.
#include <deque>
#include <memory>
#include <string>

#include "server/area/topo_map.h"
#include "server/nn/behavior_net.h"
#include "server/sim/depth_image.h"

namespace gnbench {

// The five networks of one profile (models/compact by default).
struct BehaviorNets {
  std::shared_ptr<BehaviorNet> nets[kNumBehaviors];
  // Loads DIR/{cf,fd,tl,tr,s}.gnw; throws naming the missing or bad file.
  static BehaviorNets Load(const std::string& dir);
};

// depth metres -> one normalised channel (rounded to millimetres first, as the dataset stores it).
FeatureMap DepthFrame(const DepthImage& depth);

class BehaviorExecutor {
 public:
  explicit BehaviorExecutor(const BehaviorNets& nets);
  const NetConfig& config() const { return config_; }
  void Reset();  // a new episode
  // This step's image; call once per step before Stack or Run.
  void Push(const DepthImage& depth);
  const FeatureMap& frame() const { return frames_.back(); }
  // The most recent `n` frames as channels, oldest first (the first frame repeated at the start of
  // an episode, as the training stacks are); n at most config().stack.
  FeatureMap Stack(int n) const;
  // The command of `behavior`'s network on the current history, capped; Action::behavior set.
  struct Command {
    double v = 0.0, w = 0.0;
  };
  Command Run(int behavior);

 private:
  std::unique_ptr<BehaviorNet> nets_[kNumBehaviors];  // own copies: an LSTM keeps state
  // A second copy of each LSTM behaviour, its state started seq_len / 2 steps after the first's.
  std::unique_ptr<BehaviorNet> twins_[kNumBehaviors];
  NetConfig config_;
  int running_ = -1;  // the behaviour of the previous Run
  int steps_ = 0;     // Runs of the running behaviour before this one
  std::deque<FeatureMap> frames_;  // newest last
};

}  // namespace gnbench
