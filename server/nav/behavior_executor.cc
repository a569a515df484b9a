#include "server/nav/behavior_executor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "server/nn/ensemble.h"
#include "server/sim/robot.h"

namespace gnbench {

BehaviorNets BehaviorNets::Load(const std::string& dir) {
  static const char* names[kNumBehaviors] = {"cf", "fd", "tl", "tr", "s"};
  BehaviorNets n;
  for (int b = 0; b < kNumBehaviors; ++b) {
    const std::vector<std::string> paths = EnsembleMemberPaths(dir, names[b]);
    for (size_t k = 0; k < paths.size(); ++k) {
      const std::string& path = paths[k];
      std::shared_ptr<BehaviorNet> net = BehaviorNet::Load(path);
      if (net->name() != names[b]) {
        throw std::runtime_error(path + ": network: '" + net->name() + "', expected '" + names[b] +
                                 "'");
      }
      if (k > 0) {
        const NetConfig& f = n.nets[b][0]->config();
        const NetConfig& o = net->config();
        if (!f.SameInput(o) || net->recurrent() != n.nets[b][0]->recurrent() ||
            o.seq_len != f.seq_len) {
          throw std::runtime_error(path + ": an ensemble member must take the input of " + dir +
                                   "/" + names[b] +
                                   ".gnw and be of its kind (image, stack, recurrence, seq_len)");
        }
      }
      n.nets[b].push_back(std::move(net));
    }
  }
  const NetConfig& c = n.nets[0][0]->config();
  for (int b = 1; b < kNumBehaviors; ++b) {
    const NetConfig& o = n.nets[b][0]->config();
    if (o.width != c.width || o.height != c.height)
      throw std::runtime_error(dir + ": the networks take different image sizes");
  }
  // A burn-in is an LSTM's, and no longer than the windows it learnt from (the executor keeps as
  // many frames as the longest burn-in and the current frame need, cf's stack at least).
  for (int b = 0; b < kNumBehaviors; ++b) {
    for (std::size_t k = 0; k < n.nets[b].size(); ++k) {
      const NetConfig& o = n.nets[b][k]->config();
      if (o.burn_in > 0 && (!n.nets[b][k]->recurrent() || o.burn_in > o.seq_len)) {
        throw std::runtime_error(
            EnsembleMemberPaths(dir, names[b])[k] + ": burn_in " + std::to_string(o.burn_in) +
            ": only an LSTM behaviour's, and at most " + std::to_string(o.seq_len) +
            " (its seq_len, the frames of the windows it learnt from)");
      }
    }
  }
  return n;
}

FeatureMap DepthFrame(const DepthImage& depth) {
  FeatureMap f;
  f.channels = 1;
  f.height = depth.height;
  f.width = depth.width;
  f.data.resize(1, static_cast<Eigen::Index>(f.height) * f.width);
  for (int i = 0; i < f.height * f.width; ++i)
    f.data(0, i) = NormaliseDepth(std::round(depth.depth[i] * 1000.0f) / 1000.0f);
  return f;
}

BehaviorExecutor::BehaviorExecutor(const BehaviorNets& nets) {
  for (int b = 0; b < kNumBehaviors; ++b) {
    if (nets.nets[b].empty())
      throw std::invalid_argument("behaviour networks: none for behaviour " + std::to_string(b));
    for (const auto& n : nets.nets[b]) {
      Member m;
      m.net = std::make_unique<BehaviorNet>(*n);
      if (n->recurrent()) m.twin = std::make_unique<BehaviorNet>(*n);
      members_[b].push_back(std::move(m));
    }
  }
  config_ = members_[0][0].net->config();
  history_ = config_.stack;
  for (const auto& members : members_) {
    for (const Member& m : members) {
      if (m.net->recurrent()) history_ = std::max(history_, m.net->config().burn_in + 1);
    }
  }
}

void BehaviorExecutor::Reset() {
  running_ = -1;
  frames_.clear();
  pushed_ = 0;
  for (auto& members : members_) {
    for (Member& m : members) m.encoded.clear();
  }
}

void BehaviorExecutor::Push(const DepthImage& depth) {
  if (depth.width != config_.width || depth.height != config_.height) {
    throw std::invalid_argument("behaviour networks take " + std::to_string(config_.width) + "x" +
                                std::to_string(config_.height) + " images, got " +
                                std::to_string(depth.width) + "x" + std::to_string(depth.height));
  }
  FeatureMap f = DepthFrame(depth);
  if (frames_.empty()) {
    frames_.assign(history_, f);
  } else {
    frames_.push_back(std::move(f));
    while (static_cast<int>(frames_.size()) > history_) frames_.pop_front();
  }
  ++pushed_;
}

FeatureMap BehaviorExecutor::Stack(int n) const {
  if (n < 1 || n > static_cast<int>(frames_.size()))
    throw std::invalid_argument("depth stack: " + std::to_string(n) + " frames asked");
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

const Eigen::VectorXf& BehaviorExecutor::Encoded(Member& m, int pos) {
  const int size = static_cast<int>(frames_.size());
  const long id = std::max<long>(0, pushed_ - size + pos);
  if (m.encoded.empty()) m.encoded.assign(size, {-1, Eigen::VectorXf()});
  auto& slot = m.encoded[static_cast<std::size_t>(id % size)];
  if (slot.first != id) {
    slot = {id, m.net->Encode(frames_[pos])};
    ++encodes_;
  }
  return slot.second;
}

void BehaviorExecutor::Restart(Member& m, BehaviorNet& copy) {
  copy.Reset();
  // The burn_in frames before the current one, oldest first (the episode's first frame repeated
  // before its start, as frames_ holds it and the training windows were preceded).
  const int k = copy.config().burn_in;
  const int last = static_cast<int>(frames_.size()) - 1;  // the current frame
  for (int j = last - k; j < last; ++j) copy.StepEncoded(Encoded(m, std::max(j, 0)));
}

Eigen::Vector2f BehaviorExecutor::RunMember(Member& m, const FeatureMap& stack) {
  BehaviorNet& net = *m.net;
  if (!net.recurrent()) return net.Forward(stack);
  const int len = net.config().seq_len;
  if (steps_ == 0) {
    Restart(m, net);
    m.twin->Reset();
  }
  if (len < 2) return net.Step(frames_.back());
  // The LSTM learnt from windows of `len` frames that start where the behaviour starts and every
  // len / 2 frames after it, each from a zero state, so it never ran longer than `len` steps. Two
  // copies whose states restart every `len` steps, half a window apart, keep the command within
  // that: the first copy's for the first `len` steps, then whichever copy has run for len / 2 to
  // len - 1 steps. A copy restarts primed with the frames before (Restart), as its windows were.
  const int half = len / 2;
  BehaviorNet& twin = *m.twin;
  const Eigen::VectorXf& f = Encoded(m, static_cast<int>(frames_.size()) - 1);
  if (steps_ > 0 && steps_ % len == 0) Restart(m, net);
  if (steps_ >= half && (steps_ - half) % len == 0) Restart(m, twin);
  Eigen::Vector2f vw = net.StepEncoded(f);
  if (steps_ >= half) {
    const Eigen::Vector2f t = twin.StepEncoded(f);
    if (steps_ >= len && steps_ % len < half) vw = t;
  }
  return vw;
}

BehaviorExecutor::Command BehaviorExecutor::Run(int behavior) {
  if (behavior < 0 || behavior >= kNumBehaviors)
    throw std::invalid_argument("behaviour out of range");
  if (behavior != running_) steps_ = 0;  // a behaviour starts: its LSTMs restart
  // An ensemble's command is the mean of its members', in member order (deterministic).
  std::vector<Member>& members = members_[behavior];
  FeatureMap stack;  // the members are of one kind (Load checks): one stack for all of them
  if (!members[0].net->recurrent()) stack = Stack(config_.stack);
  Eigen::Vector2f vw = RunMember(members[0], stack);
  if (members.size() > 1) {
    for (std::size_t k = 1; k < members.size(); ++k) vw += RunMember(members[k], stack);
    vw /= static_cast<float>(members.size());
  }
  ++steps_;
  running_ = behavior;
  return {ClampLinear(static_cast<double>(vw[0])), ClampAngular(static_cast<double>(vw[1]))};
}

}  // namespace gnbench
