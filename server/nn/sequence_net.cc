#include "server/nn/sequence_net.h"

#include <stdexcept>

namespace gnbench {

std::unique_ptr<SequenceNet> SequenceNet::Load(const std::string& path) {
  const WeightFile w = WeightFile::Load(path);
  if (w.kind() != "phasenet" && w.kind() != "behavrnn") {
    throw std::runtime_error(path + ": kind: '" + w.kind() +
                             "' is not a baseline network (phasenet or behavrnn)");
  }
  auto net = std::make_unique<SequenceNet>();
  net->kind_ = w.kind();
  net->config_ = NetConfig::FromHeader(w);
  net->meta_ = w.header().value("meta", nlohmann::json::object());
  const NetConfig& c = net->config_;
  net->cnn_ = std::make_shared<Cnn>(w, "encoder", c, 1, c.feature, true);
  if (w.kind() == "phasenet") {
    net->lstm_.emplace(w, "lstm", c.feature + kNumBehaviors, c.hidden, 2);
    net->fc_ = std::make_shared<Linear>(w, "fc", c.hidden, 1);
  } else {
    net->plan_lstm_.emplace(w, "plan_lstm", kNumBehaviors, c.hidden, 2);
    net->lstm_.emplace(w, "lstm", c.feature, c.hidden, 2);
    net->fc_ = std::make_shared<Linear>(w, "fc", c.hidden, kNumBehaviors);
  }
  return net;
}

void SequenceNet::Reset() { lstm_->Reset(); }

void SequenceNet::EncodePlan(const std::vector<int>& behaviors) {
  if (!plan_lstm_) throw std::logic_error(kind_ + ": only behavrnn encodes a plan");
  plan_lstm_->Reset();
  for (int b : behaviors) {
    if (b < 0 || b >= kNumBehaviors)
      throw std::invalid_argument("behavrnn: plan behaviour out of range");
    plan_lstm_->Step(Eigen::VectorXf::Unit(kNumBehaviors, b));
  }
  lstm_->set_state(plan_lstm_->state());
}

Eigen::VectorXf SequenceNet::Step(const FeatureMap& frame, int behavior) {
  const Eigen::VectorXf f = cnn_->Forward(frame);
  if (plan_lstm_) return fc_->Forward(lstm_->Step(f));
  if (behavior < 0 || behavior >= kNumBehaviors)
    throw std::invalid_argument("phasenet: behaviour out of range");
  Eigen::VectorXf in(f.size() + kNumBehaviors);
  in << f, Eigen::VectorXf::Unit(kNumBehaviors, behavior);
  return fc_->Forward(lstm_->Step(in));
}

}  // namespace gnbench
