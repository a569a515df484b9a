#include "server/nav/graphnav_agent.h"

#include <stdexcept>
#include <unordered_map>

namespace gnbench {

LocalizerGraph ToLocalizerGraph(const TopoMap& topo, const Subgraph& s) {
  LocalizerGraph g;
  std::unordered_map<int, int> local;
  for (size_t i = 0; i < s.nodes.size(); ++i) {
    local[s.nodes[i]] = static_cast<int>(i);
    g.node_kind.push_back(static_cast<int>(topo.nodes[s.nodes[i]].category));
  }
  for (int e : s.edges) {
    g.edge_kind.push_back(static_cast<int>(topo.edges[e].behavior));
    g.senders.push_back(local.at(topo.edges[e].source));
    g.receivers.push_back(local.at(topo.edges[e].target));
  }
  return g;
}

GraphNavAgent::GraphNavAgent(const BehaviorNets& nets, std::shared_ptr<const LocalizerEnsemble> gln,
                             int particles)
    : executor_(nets), gln_(std::move(gln)), particles_(particles) {
  const NetConfig& g = gln_->config();
  const NetConfig& b = executor_.config();
  if (g.width != b.width || g.height != b.height || g.stack > b.stack) {
    throw std::invalid_argument("gln: takes " + std::to_string(g.width) + "x" +
                                std::to_string(g.height) + "x" + std::to_string(g.stack) +
                                " stacks, the behaviour networks " + std::to_string(b.width) + "x" +
                                std::to_string(b.height) + "x" + std::to_string(b.stack));
  }
}

AgentNeeds GraphNavAgent::needs() const {
  AgentNeeds n;
  n.depth = true;
  n.depth_width = executor_.config().width;
  n.depth_height = executor_.config().height;
  return n;
}

void GraphNavAgent::Reset(const EpisodeContext& context) {
  topo_ = &context.area->topo;
  plan_ = context.plan;
  centre_ = context.start_node >= 0 ? context.start_node : plan_->nodes.front();
  selector_.emplace(*topo_, plan_->nodes, plan_->behaviors);
  if (particles_ > 0) {
    filter_.emplace(*topo_, particles_, context.seed);
    filter_->Reset(centre_);
  }
  behavior_ = -1;
  executor_.Reset();
  trace_.clear();
}

Action GraphNavAgent::Act(const Observation& o) {
  executor_.Push(*o.depth);
  const Subgraph crop = CropSubgraph(*topo_, centre_);
  LocalizationStep rec;
  rec.step = o.step;
  rec.centre = centre_;
  int estimate = centre_;
  int edge_estimate = -1;
  if (!crop.edges.empty()) {
    const Eigen::VectorXf prob =
        gln_->Probabilities(executor_.Stack(gln_->config().stack), ToLocalizerGraph(*topo_, crop));
    Eigen::Index best = 0;
    prob.maxCoeff(&best);  // the first of equal maxima: the smaller edge index
    edge_estimate = crop.edges[static_cast<size_t>(best)];
    if (filter_) {
      std::vector<double> edge_p(topo_->edges.size(), 0.0);
      for (size_t k = 0; k < crop.edges.size(); ++k)
        edge_p[crop.edges[k]] = prob[static_cast<Eigen::Index>(k)];
      filter_->Predict();
      filter_->Update(ParticleFilter::NodeLikelihood(*topo_, edge_p));
      estimate = filter_->Estimate();
    } else {
      estimate = topo_->edges[edge_estimate].source;
    }
    if (record_) {
      rec.edges = crop.edges;
      rec.probability.assign(prob.data(), prob.data() + prob.size());
    }
  }
  centre_ = estimate;
  int b = selector_->Select(estimate);
  if (b < 0)
    b = behavior_ >= 0
            ? behavior_
            : static_cast<int>(plan_->behaviors.back());  // believes it is at the goal: go on
  behavior_ = b;
  Action a;
  a.behavior = b;
  a.node_estimate = estimate;
  a.edge_estimate = edge_estimate;
  const auto c = executor_.Run(b);
  a.v = c.v;
  a.w = c.w;
  if (record_) {
    rec.estimate = estimate;
    rec.behavior = b;
    trace_.push_back(std::move(rec));
  }
  return a;
}

}  // namespace gnbench
