#include "server/nav/model_set.h"

#include <stdexcept>

namespace gnbench {

std::shared_ptr<const BehaviorNets> ModelSet::behaviors() const {
  std::lock_guard<std::mutex> lock(mu_);
  if (!behaviors_) behaviors_ = std::make_shared<const BehaviorNets>(BehaviorNets::Load(dir_));
  return behaviors_;
}

std::shared_ptr<const LocalizerEnsemble> ModelSet::localizer() const {
  std::lock_guard<std::mutex> lock(mu_);
  if (!localizer_) localizer_ = LocalizerEnsemble::Load(dir_);
  return localizer_;
}

std::shared_ptr<const SequenceNet> ModelSet::baseline(const std::string& name) const {
  if (name != "phasenet" && name != "behavrnn") {
    throw std::invalid_argument("models: no baseline network named '" + name + "'");
  }
  std::lock_guard<std::mutex> lock(mu_);
  auto& net = name == "phasenet" ? phasenet_ : behavrnn_;
  if (!net) net = SequenceNet::Load(dir_ + "/" + name + ".gnw");
  return net;
}

}  // namespace gnbench
