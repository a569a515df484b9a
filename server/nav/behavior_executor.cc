#include "server/nav/behavior_executor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gnbench {

BehaviorNets BehaviorNets::Load(const std::string& dir) {
  static const char* names[kNumBehaviors] = {"cf", "fd", "tl", "tr", "s"};
  BehaviorNets n;
  for (int b = 0; b < kNumBehaviors; ++b) {
    n.nets[b] = BehaviorNet::Load(dir + "/" + names[b] + ".gnw");
    if (n.nets[b]->name() != names[b]) {
      throw std::runtime_error(dir + "/" + names[b] + ".gnw: network: '" + n.nets[b]->name() + "', expected '" + names[b] + "'");
    }
  }
  const NetConfig& c = n.nets[0]->config();
  for (int b = 1; b < kNumBehaviors; ++b) {
    const NetConfig& o = n.nets[b]->config();
    if (o.width != c.width || o.height != c.height) throw std::runtime_error(dir + ": the networks take different image sizes");
  }
  return n;
}

FeatureMap DepthFrame(const DepthImage& depth) {
  FeatureMap f;
  f.channels = 1;
  f.height = depth.height;
  f.width = depth.width;
  f.data.resize(1, static_cast<Eigen::Index>(f.height) * f.width);
  for (int i = 0; i < f.height * f.width; ++i) f.data(0, i) = NormaliseDepth(std::round(depth.depth[i] * 1000.0f) / 1000.0f);
  return f;
}

BehaviorExecutor::BehaviorExecutor(const BehaviorNets& nets) {
  for (int b = 0; b < kNumBehaviors; ++b) {
    nets_[b] = std::make_unique<BehaviorNet>(*nets.nets[b]);
    if (nets_[b]->recurrent()) twins_[b] = std::make_unique<BehaviorNet>(*nets.nets[b]);
  }
  config_ = nets_[0]->config();
}

void BehaviorExecutor::Reset() {
  running_ = -1;
  frames_.clear();
}

void BehaviorExecutor::Push(const DepthImage& depth) {
  if (depth.width != config_.width || depth.height != config_.height) {
    throw std::invalid_argument("behaviour networks take " + std::to_string(config_.width) + "x" + std::to_string(config_.height) +
                                " images, got " + std::to_string(depth.width) + "x" + std::to_string(depth.height));
  }
  FeatureMap f = DepthFrame(depth);
  if (frames_.empty()) {
    frames_.assign(config_.stack, f);
  } else {
    frames_.push_back(std::move(f));
    while (static_cast<int>(frames_.size()) > config_.stack) frames_.pop_front();
  }
}

FeatureMap BehaviorExecutor::Stack(int n) const {
  if (n < 1 || n > static_cast<int>(frames_.size())) throw std::invalid_argument("depth stack: " + std::to_string(n) + " frames asked");
  const FeatureMap& f = frames_.back();
  FeatureMap x;
  x.channels = n;
  x.height = f.height;
  x.width = f.width;
  x.data.resize(n, static_cast<Eigen::Index>(f.height) * f.width);
  const int first = static_cast<int>(frames_.size()) - n;
  for (int c = 0; c < n; ++c) x.data.row(c) = frames_[first + c].data.row(0);
  return x;
}

BehaviorExecutor::Command BehaviorExecutor::Run(int behavior) {
  if (behavior < 0 || behavior >= kNumBehaviors) throw std::invalid_argument("behaviour out of range");
  BehaviorNet& net = *nets_[behavior];
  Eigen::Vector2f vw;
  if (net.recurrent()) {
    const int len = net.config().seq_len;
    if (behavior != running_) {
      net.Reset();
      twins_[behavior]->Reset();
      steps_ = 0;
    }
    if (len < 2) {
      vw = net.Step(frames_.back());
    } else {
      // The LSTM learnt from windows of `len` frames that start where the behaviour starts and
      // every len / 2 frames after it, each from a zero state, so it never ran longer than `len`
      // steps. Two copies whose states restart every `len` steps, half a window apart, keep the
      // command within that: the first copy's for the first `len` steps, then whichever copy has
      // run for len / 2 to len - 1 steps.
      const int half = len / 2;
      BehaviorNet& twin = *twins_[behavior];
      const Eigen::VectorXf f = net.Encode(frames_.back());
      if (steps_ > 0 && steps_ % len == 0) net.Reset();
      if (steps_ >= half && (steps_ - half) % len == 0) twin.Reset();
      vw = net.StepEncoded(f);
      if (steps_ >= half) {
        const Eigen::Vector2f t = twin.StepEncoded(f);
        if (steps_ >= len && steps_ % len < half) vw = t;
      }
    }
    ++steps_;
  } else {
    vw = net.Forward(Stack(config_.stack));
  }
  running_ = behavior;
  return {std::clamp(static_cast<double>(vw[0]), -0.5, 0.5), std::clamp(static_cast<double>(vw[1]), -1.5, 1.5)};
}

}  // namespace gnbench
