#pragma once
// GraphNav and GraphNavPF (the paper's Sec. V): each step the GLN scores the edges of the
// subgraph cropped around the current centre from the depth stack (the mean of an ensemble's
// softmaxes, see LocalizerEnsemble). GraphNav takes the most
// probable edge and is at its source node; GraphNavPF feeds the edge probabilities (summed per
// node over its outgoing edges) to a particle filter over nodes and is at the filter's estimate.
// That node is the next step's crop centre (the start node at the first step), and the
// BehaviorSelector's behaviour for it runs on the behaviour networks. Only the depth images, the
// map, the plan and the start node are used.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "server/eval/agent.h"
#include "server/nav/behavior_executor.h"
#include "server/nav/particle_filter.h"
#include "server/nav/subgraph.h"
#include "server/nn/graph_localizer.h"

namespace gnbench {

// One step of localisation, kept when recording (the Fig. 6 picture).
struct LocalizationStep {
  int step = 0;
  int centre = -1;                 // the crop centre this step
  std::vector<int> edges;          // the subgraph's edges (map indices)
  std::vector<float> probability;  // the GLN's softmax over them (the members' mean)
  int estimate = -1;               // the node the agent is at after this step
  int behavior = -1;
};

// The crop as the GLN's input graph: node categories, edge behaviours, local senders/receivers.
LocalizerGraph ToLocalizerGraph(const TopoMap& topo, const Subgraph& s);

class GraphNavAgent final : public Agent {
 public:
  // `particles` > 0 makes it GraphNavPF.
  GraphNavAgent(const BehaviorNets& nets, std::shared_ptr<const LocalizerEnsemble> gln,
                int particles);
  std::string name() const override { return particles_ > 0 ? "graphnav_pf" : "graphnav"; }
  AgentNeeds needs() const override;
  void Reset(const EpisodeContext& context) override;
  Action Act(const Observation& observation) override;

  void set_record(bool on) { record_ = on; }
  const std::vector<LocalizationStep>& trace() const { return trace_; }

 private:
  BehaviorExecutor executor_;
  std::shared_ptr<const LocalizerEnsemble> gln_;
  int particles_;
  const TopoMap* topo_ = nullptr;
  const Plan* plan_ = nullptr;
  std::optional<ParticleFilter> filter_;
  std::optional<BehaviorSelector> selector_;
  int centre_ = -1;
  int behavior_ = -1;
  bool record_ = false;
  std::vector<LocalizationStep> trace_;
};

}  // namespace gnbench
