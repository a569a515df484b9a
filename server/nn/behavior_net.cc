#include "server/nn/behavior_net.h"

#include <stdexcept>

namespace gnbench {

NetConfig NetConfig::FromHeader(const WeightFile& w) {
  NetConfig c;
  try {
    const auto& j = w.header().at("config");
    c.width = j.at("width");
    c.height = j.at("height");
    c.stack = j.at("stack");
    c.feature = j.at("feature");
    c.hidden = j.at("hidden");
    c.channels = j.at("channels").get<std::vector<int>>();
    c.kernels = j.at("kernels").get<std::vector<int>>();
    const auto head = j.at("head").get<std::vector<int>>();
    if (head.size() != 2 || c.channels.size() != c.kernels.size() || c.channels.empty()) {
      throw std::runtime_error("inconsistent layer lists");
    }
    c.seq_len = j.value("seq_len", 0);
    if (c.seq_len < 0 || c.seq_len == 1)
      throw std::runtime_error("seq_len: " + std::to_string(c.seq_len) + " (0, or at least 2)");
    c.burn_in = j.value("burn_in", 0);
    if (c.burn_in < 0)
      throw std::runtime_error("burn_in: " + std::to_string(c.burn_in) + " (0 or more frames)");
    c.head_h = head[0];
    c.head_w = head[1];
  } catch (const std::exception& e) {
    throw std::runtime_error(w.path() + ": config: " + e.what());
  }
  return c;
}

Cnn::Cnn(const WeightFile& w, const std::string& prefix, const NetConfig& c, int in_channels,
         int out, bool relu_out) {
  int in = in_channels;
  for (size_t i = 0; i < c.channels.size(); ++i) {
    const std::string p = prefix + ".blocks." + std::to_string(i);
    layers_.emplace_back(w, p + ".conv", in, c.channels[i], c.kernels[i], c.kernels[i], 2,
                         p + ".bn", true);
    in = c.channels[i];
  }
  layers_.emplace_back(w, prefix + ".head", in, out, c.head_h, c.head_w, 1, "", relu_out);
}

Eigen::VectorXf Cnn::Forward(const FeatureMap& x) const {
  FeatureMap y = layers_.front().Forward(x);
  for (size_t i = 1; i < layers_.size(); ++i) y = layers_[i].Forward(y);
  if (y.height != 1 || y.width != 1) {
    throw std::invalid_argument("cnn: the input does not reduce to 1x1 (got " +
                                std::to_string(y.height) + "x" + std::to_string(y.width) + ")");
  }
  return Eigen::Map<const Eigen::VectorXf>(y.data.data(), y.channels);
}

std::unique_ptr<BehaviorNet> BehaviorNet::Load(const std::string& path) {
  const WeightFile w = WeightFile::Load(path);
  auto net = std::make_unique<BehaviorNet>();
  net->name_ = w.network();
  net->config_ = NetConfig::FromHeader(w);
  const NetConfig& c = net->config_;
  if (w.kind() == "cnn") {
    net->cnn_ = std::make_shared<Cnn>(w, "cnn", c, c.stack, 2, false);
  } else if (w.kind() == "lstm") {
    net->cnn_ = std::make_shared<Cnn>(w, "encoder", c, 1, c.feature, true);
    net->lstm_.emplace(w, "lstm", c.feature, c.hidden, 2);
    net->fc_ = std::make_shared<Linear>(w, "fc", c.hidden, 2);
  } else {
    throw std::runtime_error(path + ": kind: '" + w.kind() +
                             "' is not a behaviour network (cnn or lstm)");
  }
  return net;
}

Eigen::Vector2f BehaviorNet::Forward(const FeatureMap& stack) const {
  if (lstm_) throw std::logic_error(name_ + " is recurrent: use Step");
  return cnn_->Forward(stack);
}

void BehaviorNet::Reset() {
  if (lstm_) lstm_->Reset();
}

Eigen::Vector2f BehaviorNet::Step(const FeatureMap& frame) {
  if (!lstm_) throw std::logic_error(name_ + " is not recurrent: use Forward");
  return StepEncoded(Encode(frame));
}

Eigen::VectorXf BehaviorNet::Encode(const FeatureMap& frame) const {
  if (!lstm_) throw std::logic_error(name_ + " is not recurrent: use Forward");
  return cnn_->Forward(frame);
}

Eigen::Vector2f BehaviorNet::StepEncoded(const Eigen::VectorXf& feature) {
  if (!lstm_) throw std::logic_error(name_ + " is not recurrent: use Forward");
  return fc_->Forward(lstm_->Step(feature));
}

}  // namespace gnbench
