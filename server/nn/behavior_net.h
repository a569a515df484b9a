#pragma once
// The behaviour networks in C++ (the paper's Sec. V-D): cf and fd map a stack of the most recent
// depth frames to (v, w) through a CNN; tl, tr and s encode each frame with a CNN and run a
// 2-layer LSTM whose state the caller resets when the behaviour starts. Built from a weight file
// whose header holds the profile's configuration (scripts/nn/gnbench_nn.py).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "server/nn/layers.h"
#include "server/nn/weights.h"

namespace gnbench {

struct NetConfig {
  int width = 0, height = 0, stack = 0, feature = 0, hidden = 0;
  std::vector<int> channels, kernels;
  int head_h = 0, head_w = 0;
  // The LSTM behaviours' training windows (frames; 0 where the header has none): windows of
  // seq_len frames starting at a run's start and every seq_len / 2 frames after it.
  int seq_len = 0;
  // The LSTM behaviours' burn-in (frames; 0 where the header has none): each training window was
  // preceded by the burn_in frames before it, run without a loss, so the agent primes a restarted
  // LSTM with its last burn_in frames.
  int burn_in = 0;
  static NetConfig FromHeader(const WeightFile& w);  // throws naming the file and field
  // Whether a network of `o` reads the same input (image size and stack) as this one's: the
  // members of an ensemble must.
  bool SameInput(const NetConfig& o) const {
    return width == o.width && height == o.height && stack == o.stack;
  }
};

// A CNN as the supplement's tables: conv k/2 blocks (folded BN, ReLU, no padding), then a conv
// over what remains of the image to `out` values.
class Cnn {
 public:
  Cnn(const WeightFile& w, const std::string& prefix, const NetConfig& c, int in_channels, int out,
      bool relu_out);
  Eigen::VectorXf Forward(const FeatureMap& x) const;

 private:
  std::vector<Conv2d> layers_;
};

class BehaviorNet {
 public:
  // Throws std::runtime_error naming the file and tensor when the file does not fit.
  static std::unique_ptr<BehaviorNet> Load(const std::string& path);
  const std::string& name() const { return name_; }
  bool recurrent() const { return lstm_.has_value(); }
  const NetConfig& config() const { return config_; }
  // cf, fd: the stack (config().stack channels of height x width, oldest first, values depth/3.5).
  Eigen::Vector2f Forward(const FeatureMap& stack) const;
  // tl, tr, s: one frame (1 channel); Reset() at the start of the behaviour.
  void Reset();
  Eigen::Vector2f Step(const FeatureMap& frame);
  // Step split in two, so that copies with their own state can share one encoding of a frame.
  Eigen::VectorXf Encode(const FeatureMap& frame) const;
  Eigen::Vector2f StepEncoded(const Eigen::VectorXf& feature);

 private:
  std::string name_;
  NetConfig config_;
  // Weights are shared by copies; the LSTM state is each copy's own.
  std::shared_ptr<const Cnn> cnn_;
  std::shared_ptr<const Linear> fc_;
  std::optional<LstmStack> lstm_;
};

// depth metres -> [0, 1] (clipped at 3.5 m), the networks' input scale.
inline float NormaliseDepth(float metres) { return std::min(std::max(metres, 0.0f), 3.5f) / 3.5f; }

}  // namespace gnbench
