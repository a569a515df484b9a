#include "server/nav/particle_filter.h"

#include <algorithm>
#include <stdexcept>

namespace gnbench {

ParticleFilter::ParticleFilter(const TopoMap& topo, int particles, unsigned seed, double stay,
                               Motion motion)
    : topo_(topo),
      stay_(stay),
      moves_(topo.nodes.size()),
      rng_(seed),
      particles_(static_cast<size_t>(particles), 0) {
  if (particles < 1) throw std::invalid_argument("particle filter: at least one particle");
  if (!(stay >= 0 && stay <= 1))
    throw std::invalid_argument("particle filter: stay probability outside [0, 1]");
  for (size_t n = 0; n < topo.nodes.size(); ++n) {
    // The successors in the order of the node's edges, then (kNeighbours) the predecessors in
    // the order of its incoming edges, each node once and never the node itself.
    std::vector<int>& m = moves_[n];
    auto add = [&](int node) {
      if (node != static_cast<int>(n) && std::find(m.begin(), m.end(), node) == m.end())
        m.push_back(node);
    };
    for (int e : topo.out_edges[n]) add(topo.edges[e].target);
    if (motion == Motion::kNeighbours) {
      for (int e : topo.in_edges[n]) add(topo.edges[e].source);
    }
  }
}

void ParticleFilter::Reset(int start_node) {
  if (start_node < 0 || start_node >= static_cast<int>(topo_.nodes.size()))
    throw std::out_of_range("start node");
  std::fill(particles_.begin(), particles_.end(), start_node);
}

void ParticleFilter::Predict() {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int& p : particles_) {
    const std::vector<int>& m = moves_[p];
    if (m.empty() || u(rng_) < stay_) continue;
    std::uniform_int_distribution<size_t> pick(0, m.size() - 1);
    p = m[pick(rng_)];
  }
}

void ParticleFilter::Update(const std::vector<double>& likelihood) {
  if (likelihood.size() != topo_.nodes.size())
    throw std::invalid_argument("particle filter: one likelihood per node");
  std::vector<double> cumulative(particles_.size());
  double total = 0;
  for (size_t i = 0; i < particles_.size(); ++i) {
    total += std::max(0.0, likelihood[particles_[i]]);
    cumulative[i] = total;
  }
  if (!(total > 0)) return;
  // Systematic resampling: one uniform offset, N evenly spaced pointers.
  std::uniform_real_distribution<double> u(0.0, total / particles_.size());
  const double step = total / particles_.size();
  double pointer = u(rng_);
  std::vector<int> next(particles_.size());
  size_t j = 0;
  for (size_t i = 0; i < particles_.size(); ++i, pointer += step) {
    while (j + 1 < cumulative.size() && cumulative[j] < pointer) ++j;
    next[i] = particles_[j];
  }
  particles_.swap(next);
}

std::vector<double> ParticleFilter::NodeLikelihood(const TopoMap& topo,
                                                   const std::vector<double>& edge_probability) {
  if (edge_probability.size() != topo.edges.size())
    throw std::invalid_argument("particle filter: one probability per edge");
  std::vector<double> l(topo.nodes.size(), 0.0);
  for (size_t e = 0; e < topo.edges.size(); ++e) l[topo.edges[e].source] += edge_probability[e];
  return l;
}

std::vector<double> ParticleFilter::Histogram() const {
  std::vector<double> h(topo_.nodes.size(), 0.0);
  for (int p : particles_) h[p] += 1.0 / particles_.size();
  return h;
}

int ParticleFilter::Estimate() const {
  const std::vector<double> h = Histogram();
  return static_cast<int>(std::max_element(h.begin(), h.end()) - h.begin());
}

BehaviorSelector::BehaviorSelector(const TopoMap& topo, const std::vector<int>& plan_nodes,
                                   const std::vector<Behavior>& plan_behaviors)
    : index_of_(topo.nodes.size(), -1), behaviors_(plan_behaviors) {
  if (plan_nodes.size() != plan_behaviors.size() + 1)
    throw std::invalid_argument("selector: one behaviour per plan edge");
  for (size_t i = 0; i < plan_nodes.size(); ++i) index_of_.at(plan_nodes[i]) = static_cast<int>(i);
}

int BehaviorSelector::Select(int estimated_node) {
  if (estimated_node >= 0 && estimated_node < static_cast<int>(index_of_.size()) &&
      index_of_[estimated_node] >= 0) {
    last_ = index_of_[estimated_node];
  }
  if (last_ >= static_cast<int>(behaviors_.size())) return -1;
  return static_cast<int>(behaviors_[last_]);
}

}  // namespace gnbench
