#pragma once
// The networks of one models folder (models/compact, or a folder of the user's): the behaviour
// networks, the GLN ensemble and the two baselines' sequence networks. Each part is read from its
// files the first time an agent asks for it (so an agent that needs no GLN never reads one) and is
// immutable from then on: every agent made from the set shares it read-only, across threads.
#include <memory>
#include <mutex>
#include <string>

#include "server/nav/behavior_executor.h"
#include "server/nn/graph_localizer.h"
#include "server/nn/sequence_net.h"

namespace gnbench {

class ModelSet {
 public:
  explicit ModelSet(std::string dir) : dir_(std::move(dir)) {}
  const std::string& dir() const { return dir_; }
  // Throw naming the missing or malformed file.
  std::shared_ptr<const BehaviorNets> behaviors() const;
  std::shared_ptr<const LocalizerEnsemble> localizer() const;
  // "phasenet" or "behavrnn": DIR/NAME.gnw.
  std::shared_ptr<const SequenceNet> baseline(const std::string& name) const;

 private:
  std::string dir_;
  mutable std::mutex mu_;
  mutable std::shared_ptr<const BehaviorNets> behaviors_;
  mutable std::shared_ptr<const LocalizerEnsemble> localizer_;
  mutable std::shared_ptr<const SequenceNet> phasenet_, behavrnn_;
};

}  // namespace gnbench
