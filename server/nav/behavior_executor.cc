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
  for (int b = 0; b < kNumBehaviors; ++b) nets_[b] = std::make_unique<BehaviorNet>(*nets.nets[b]);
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
    if (behavior != running_) net.Reset();
    vw = net.Step(frames_.back());
  } else {
    vw = net.Forward(Stack(config_.stack));
  }
  running_ = behavior;
  return {std::clamp(static_cast<double>(vw[0]), -0.5, 0.5), std::clamp(static_cast<double>(vw[1]), -1.5, 1.5)};
}

}  // namespace gnbench
