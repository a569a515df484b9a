#include "server/nn/graph_localizer.h"

#include <stdexcept>

#include "server/nn/ensemble.h"

namespace gnbench {

std::unique_ptr<GraphLocalizer> GraphLocalizer::Load(const std::string& path) {
  const WeightFile w = WeightFile::Load(path);
  if (w.kind() != "gln")
    throw std::runtime_error(path + ": kind: '" + w.kind() +
                             "' is not a graph localisation network");
  auto g = std::make_unique<GraphLocalizer>();
  g->config_ = NetConfig::FromHeader(w);
  int D = 0, E = 0, H = 0;
  try {
    const auto& c = w.header().at("config");
    D = c.at("global");
    E = c.at("embed");
    H = c.at("hidden");
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": config: " + e.what());
  }
  g->embed_ = E;
  g->cnn_ = std::make_unique<Cnn>(w, "cnn", g->config_, g->config_.stack, D, true);
  const NamedTensor& ne = w.Get("node_embed.weight", {3, E});
  const NamedTensor& ee = w.Get("edge_embed.weight", {5, E});
  g->node_embed_ = Eigen::Map<const RowMatrix>(ne.data.data(), 3, E);
  g->edge_embed_ = Eigen::Map<const RowMatrix>(ee.data.data(), 5, E);
  g->block1_ = std::make_unique<GnBlock>(Mlp::Load(w, "edge1", {E + 2 * E + D, H, H, H, H}),
                                         Mlp::Load(w, "node1", {H + E + D, H, H, H, H}),
                                         Mlp::Load(w, "global1", {H + H + D, H, H, H, H}));
  g->edge2_ = Mlp::Load(w, "edge2", {H + 2 * H + H, H, H, H, 1});
  return g;
}

Eigen::VectorXf GraphLocalizer::Logits(const FeatureMap& stack, const LocalizerGraph& lg) const {
  const size_t n = lg.node_kind.size(), m = lg.edge_kind.size();
  if (lg.senders.size() != m || lg.receivers.size() != m)
    throw std::invalid_argument("gln: one sender and receiver per edge");
  Graph g;
  g.nodes.resize(static_cast<Eigen::Index>(n), embed_);
  g.edges.resize(static_cast<Eigen::Index>(m), embed_);
  for (size_t i = 0; i < n; ++i) {
    if (lg.node_kind[i] < 0 || lg.node_kind[i] > 2)
      throw std::invalid_argument("gln: node kind out of range");
    g.nodes.row(static_cast<Eigen::Index>(i)) = node_embed_.row(lg.node_kind[i]);
  }
  for (size_t k = 0; k < m; ++k) {
    if (lg.edge_kind[k] < 0 || lg.edge_kind[k] > 4)
      throw std::invalid_argument("gln: edge behaviour out of range");
    g.edges.row(static_cast<Eigen::Index>(k)) = edge_embed_.row(lg.edge_kind[k]);
  }
  g.senders = lg.senders;
  g.receivers = lg.receivers;
  g.global = cnn_->Forward(stack);
  const Graph h = block1_->Forward(g);
  RowMatrix in(static_cast<Eigen::Index>(m), h.edges.cols() + 2 * h.nodes.cols() + h.global.size());
  for (size_t k = 0; k < m; ++k) {
    in.row(static_cast<Eigen::Index>(k)) << h.edges.row(static_cast<Eigen::Index>(k)),
        h.nodes.row(lg.receivers[k]), h.nodes.row(lg.senders[k]), h.global.transpose();
  }
  return edge2_.Forward(in).col(0);
}

Eigen::VectorXf Softmax(const Eigen::VectorXf& logits) {
  const Eigen::VectorXf p = (logits.array() - logits.maxCoeff()).exp().matrix();
  return p / p.sum();
}

LocalizerEnsemble::LocalizerEnsemble(std::vector<std::shared_ptr<const GraphLocalizer>> members)
    : members_(std::move(members)) {
  if (members_.empty()) throw std::invalid_argument("gln ensemble: no member");
  const NetConfig& f = members_.front()->config();
  for (size_t k = 1; k < members_.size(); ++k) {
    const NetConfig& o = members_[k]->config();
    if (!f.SameInput(o)) {
      throw std::invalid_argument(
          "gln ensemble: member " + std::to_string(k + 1) + " takes " + std::to_string(o.width) +
          "x" + std::to_string(o.height) + "x" + std::to_string(o.stack) + " stacks, the first " +
          std::to_string(f.width) + "x" + std::to_string(f.height) + "x" + std::to_string(f.stack));
    }
  }
}

std::shared_ptr<const LocalizerEnsemble> LocalizerEnsemble::Load(const std::string& dir) {
  std::vector<std::shared_ptr<const GraphLocalizer>> members;
  for (const std::string& path : EnsembleMemberPaths(dir, "gln")) {
    std::shared_ptr<const GraphLocalizer> g = GraphLocalizer::Load(path);
    if (!members.empty()) {
      if (!members.front()->config().SameInput(g->config())) {
        throw std::runtime_error(path + ": an ensemble member must take the input of " + dir +
                                 "/gln.gnw (image, stack)");
      }
    }
    members.push_back(std::move(g));
  }
  return std::make_shared<const LocalizerEnsemble>(std::move(members));
}

Eigen::VectorXf LocalizerEnsemble::Probabilities(const FeatureMap& stack,
                                                 const LocalizerGraph& g) const {
  Eigen::VectorXf sum = Softmax(members_.front()->Logits(stack, g));
  for (size_t k = 1; k < members_.size(); ++k) sum += Softmax(members_[k]->Logits(stack, g));
  return sum / static_cast<float>(members_.size());
}

}  // namespace gnbench
