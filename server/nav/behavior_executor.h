#pragma once
// What every learned agent shares once it has chosen a behaviour: the five behaviour networks of
// a profile, the episode's depth history (normalised as the networks take it), an LSTM's state
// reset when its behaviour starts and kept within the length of the windows it learnt from, and
// the command capped like the robot.
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "server/area/topo_map.h"
#include "server/nn/behavior_net.h"
#include "server/sim/depth_image.h"

namespace gnbench {

// The five networks of one profile (models/compact by default). A behaviour may have several
// members, networks of one architecture trained alike from different seeds (an ensemble): its
// command is the mean of theirs.
struct BehaviorNets {
  std::vector<std::shared_ptr<BehaviorNet>> nets[kNumBehaviors];  // at least one each
  // Loads DIR/{cf,fd,tl,tr,s}.gnw and each behaviour's further members DIR/NAME.2.gnw,
  // DIR/NAME.3.gnw, ... while they exist; throws naming the missing or bad file, or a member that
  // differs from the first in input or kind.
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
  // Frames an LSTM member's CNN has encoded since the executor was made (each member encodes a
  // frame of the history once; a restart's burn-in reuses the encodings its member already made).
  long encodes() const { return encodes_; }

 private:
  struct Member {
    std::unique_ptr<BehaviorNet> net;   // own copy: an LSTM keeps state
    std::unique_ptr<BehaviorNet> twin;  // an LSTM's second copy, started seq_len / 2 steps later
    // An LSTM's encodings of the frames of the history, slot id % history, with the frame's id
    // (-1: none); net and twin share weights, so one encoding serves both.
    std::vector<std::pair<long, Eigen::VectorXf>> encoded;
  };
  // One member's command; `stack` is the depth stack of a non-recurrent behaviour (unused by an
  // LSTM).
  Eigen::Vector2f RunMember(Member& m, const FeatureMap& stack);
  // The encoding of frames_[pos] by the member's CNN, made once per frame and member.
  const Eigen::VectorXf& Encoded(Member& m, int pos);
  // An LSTM copy of `m` with its state reset, then run over the config().burn_in frames before the
  // current one.
  void Restart(Member& m, BehaviorNet& copy);
  std::vector<Member> members_[kNumBehaviors];
  NetConfig config_;
  int running_ = -1;  // the behaviour of the previous Run
  int steps_ = 0;     // Runs of the running behaviour before this one
  int history_ = 0;   // frames kept: cf's stack, or a longer burn-in and the current frame
  std::deque<FeatureMap> frames_;  // newest last, history_ of them
  long pushed_ =
      0;  // frames pushed this episode: frames_[pos] is frame max(0, pushed_ - size + pos)
  long encodes_ = 0;
};

}  // namespace gnbench
