#include "server/agents/builtin.h"

#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>

#include "server/expert/expert_agent.h"
#include "server/nav/baseline_agents.h"
#include "server/nav/graphnav_agent.h"
#include "server/nav/gtl_agent.h"
#include "server/nav/model_set.h"

namespace gnbench {
namespace {

// The model sets of the folders a registry's agents were made from, one per folder. The default
// folder's stays for the registry's life; another folder's (a leaderboard submission's weights)
// lives as long as an agent made from it holds its networks, so that memory does not grow with
// the number of folders ever used.
class ModelSets {
 public:
  explicit ModelSets(std::string default_dir) : default_dir_(std::move(default_dir)) {}
  std::shared_ptr<const ModelSet> Get(const std::string& dir) {
    std::lock_guard<std::mutex> lock(mu_);
    if (dir == default_dir_) {
      if (!default_set_) default_set_ = std::make_shared<const ModelSet>(dir);
      return default_set_;
    }
    std::erase_if(others_, [](const auto& kv) { return kv.second.expired(); });
    std::shared_ptr<const ModelSet> set = others_[dir].lock();
    if (!set) {
      set = std::make_shared<const ModelSet>(dir);
      others_[dir] = set;
    }
    return set;
  }

 private:
  std::mutex mu_;
  const std::string default_dir_;
  std::shared_ptr<const ModelSet> default_set_;
  std::map<std::string, std::weak_ptr<const ModelSet>> others_;
};

}  // namespace

std::string DefaultModelsDir() {
  if (const char* m = std::getenv("GNBENCH_MODELS")) return m;
  return GNBENCH_MODELS_DIR;
}

AgentRegistry BuiltinAgents(const std::string& models_dir) {
  AgentRegistry r(models_dir);
  auto sets = std::make_shared<ModelSets>(models_dir);
  r.Add("expert", "privileged: the plan-consistent search, elastic band and path controller",
        [](const AgentSpec& spec) {
          CheckOptions(spec, {});
          return std::make_unique<ExpertAgent>();
        });
  r.Add("gtl", "the behaviour networks along the plan, switched by ground-truth localisation",
        [sets](const AgentSpec& spec) {
          CheckOptions(spec, {});
          return std::make_unique<GtlAgent>(*sets->Get(spec.models_dir)->behaviors());
        });
  r.Add("graphnav", "GraphNav: the GLN localises on the plan's subgraph, no particle filter",
        [sets](const AgentSpec& spec) {
          CheckOptions(spec, {});
          const auto set = sets->Get(spec.models_dir);
          return std::make_unique<GraphNavAgent>(*set->behaviors(), set->localizer(), 0);
        });
  r.Add("graphnav_pf", "GraphNav with the particle filter over the GLN's edge probabilities",
        [sets](const AgentSpec& spec) {
          CheckOptions(spec, {"particles"});
          const int particles = IntOption(spec, "particles", kGraphNavParticles, 1, 100000);
          const auto set = sets->Get(spec.models_dir);
          return std::make_unique<GraphNavAgent>(*set->behaviors(), set->localizer(), particles);
        });
  r.Add("phasenet", "baseline: PhaseNet's phase estimate selects the behaviour",
        [sets](const AgentSpec& spec) {
          CheckOptions(spec, {});
          const auto set = sets->Get(spec.models_dir);
          return std::make_unique<PhaseNetAgent>(*set->behaviors(), *set->baseline("phasenet"));
        });
  r.Add("behavrnn", "baseline: a recurrent network selects the behaviour",
        [sets](const AgentSpec& spec) {
          CheckOptions(spec, {});
          const auto set = sets->Get(spec.models_dir);
          return std::make_unique<BehavRnnAgent>(*set->behaviors(), *set->baseline("behavrnn"));
        });
  return r;
}

}  // namespace gnbench
