#include "server/nav/agents.h"

#include <cstdlib>
#include <memory>
#include <mutex>

#include "server/eval/suite.h"
#include "server/nav/baseline_agents.h"
#include "server/nav/graphnav_agent.h"
#include "server/nav/gtl_agent.h"

namespace gnbench {
namespace {

std::mutex load_mutex;

std::shared_ptr<const BehaviorNets> Nets() {
  static std::shared_ptr<const BehaviorNets> nets;
  std::lock_guard<std::mutex> lock(load_mutex);
  if (!nets) nets = std::make_shared<const BehaviorNets>(BehaviorNets::Load(DefaultModelsDir()));
  return nets;
}

std::shared_ptr<const LocalizerEnsemble> Gln() {
  static std::shared_ptr<const LocalizerEnsemble> gln;
  std::lock_guard<std::mutex> lock(load_mutex);
  if (!gln) gln = LocalizerEnsemble::Load(DefaultModelsDir());
  return gln;
}

std::shared_ptr<const SequenceNet> Baseline(const std::string& name) {
  static std::shared_ptr<const SequenceNet> phasenet, behavrnn;
  std::lock_guard<std::mutex> lock(load_mutex);
  auto& net = name == "phasenet" ? phasenet : behavrnn;
  if (!net) net = SequenceNet::Load(DefaultModelsDir() + "/" + name + ".gnw");
  return net;
}

}  // namespace

std::string DefaultModelsDir() {
  if (const char* m = std::getenv("GNBENCH_MODELS")) return m;
  return GNBENCH_MODELS_DIR;
}

void RegisterNavAgents() {
  RegisterAgent("gtl", [] { return std::make_unique<GtlAgent>(*Nets()); });
  RegisterAgent("graphnav", [] { return std::make_unique<GraphNavAgent>(*Nets(), Gln(), 0); });
  RegisterAgent("graphnav_pf", [] { return std::make_unique<GraphNavAgent>(*Nets(), Gln(), kGraphNavParticles); });
  RegisterAgent("phasenet", [] { return std::make_unique<PhaseNetAgent>(*Nets(), *Baseline("phasenet")); });
  RegisterAgent("behavrnn", [] { return std::make_unique<BehavRnnAgent>(*Nets(), *Baseline("behavrnn")); });
}

}  // namespace gnbench
