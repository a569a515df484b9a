#pragma once
// The particle filter over topological-map nodes (the paper's Sec. V-C and supplement): motion
// model stay with p = 0.8, else move to one of the node's successors uniformly (or, with
// Motion::kNeighbours, to any node an edge joins it to, either way; graphnav_pf drove worse with
// it, README "GraphNav, GraphNavPF and the baselines"); measurement model
// p(z | x) = the GLN's edge probabilities summed over x's outgoing edges; seeded systematic
// resampling. Its estimate (the node holding the most particles) is the next crop centre.
#include <random>
#include <vector>

#include "server/area/topo_map.h"

namespace gnbench {

class ParticleFilter {
 public:
  // Where a particle that moves may go: a node at the end of one of its edges (kSuccessors) or at
  // either end of an edge it is on, the map's edges read both ways (kNeighbours).
  enum class Motion { kSuccessors, kNeighbours };
  ParticleFilter(const TopoMap& topo, int particles, unsigned seed, double stay = 0.8,
                 Motion motion = Motion::kSuccessors);
  // The nodes a particle at `node` may move to, each once: its successors in edge order, then
  // (kNeighbours) its predecessors.
  const std::vector<int>& moves(int node) const { return moves_[node]; }
  void Reset(int start_node);
  // The motion model, one step.
  void Predict();
  // `likelihood[n]`: p(z | node n) for every node (any scale). All zero leaves the particles as
  // they are.
  void Update(const std::vector<double>& likelihood);
  // p(z | node) from edge probabilities: each node sums its outgoing edges'.
  static std::vector<double> NodeLikelihood(const TopoMap& topo,
                                            const std::vector<double>& edge_probability);
  int Estimate() const;                   // most particles; ties to the smaller index
  std::vector<double> Histogram() const;  // fraction of particles per node
  const std::vector<int>& particles() const { return particles_; }

 private:
  const TopoMap& topo_;
  double stay_;
  std::vector<std::vector<int>> moves_;
  std::mt19937_64 rng_;
  std::vector<int> particles_;
};

// The behaviour to run given a localisation estimate (the paper's rule): the behaviour of the plan
// edge leaving the estimated node when it is on the plan; otherwise that of the last valid plan
// position.
class BehaviorSelector {
 public:
  BehaviorSelector(const TopoMap& topo, const std::vector<int>& plan_nodes,
                   const std::vector<Behavior>& plan_behaviors);
  // -1 once the goal is the estimate (nothing left to run).
  int Select(int estimated_node);
  int last_valid_index() const { return last_; }

 private:
  std::vector<int> index_of_;  // node -> plan index (-1)
  std::vector<Behavior> behaviors_;
  int last_ = 0;
};

}  // namespace gnbench
