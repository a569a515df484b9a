#pragma once
// The graph localisation network in C++ (scripts/nn/gnbench_nn.py GraphLocalizer): the global
// feature from a CNN over the depth stack, learned node-category and edge-behaviour embeddings,
// a GN block, and the second block's edge MLP giving one logit per edge of the subgraph.
#include <memory>
#include <string>
#include <vector>

#include "server/nn/behavior_net.h"
#include "server/nn/graph_net.h"

namespace gnbench {

struct LocalizerGraph {
  std::vector<int> node_kind;           // 0 room, 1 hallway, 2 open space
  std::vector<int> edge_kind;           // a Behavior
  std::vector<int> senders, receivers;  // per edge, indices into node_kind
};

class GraphLocalizer {
 public:
  // Throws std::runtime_error naming the file and tensor.
  static std::unique_ptr<GraphLocalizer> Load(const std::string& path);
  const NetConfig& config() const { return config_; }
  // One logit per edge of `g`, given the stack (config().stack frames, oldest first).
  Eigen::VectorXf Logits(const FeatureMap& stack, const LocalizerGraph& g) const;

 private:
  NetConfig config_;
  int embed_ = 0;
  std::unique_ptr<Cnn> cnn_;
  RowMatrix node_embed_, edge_embed_;
  std::unique_ptr<GnBlock> block1_;
  Mlp edge2_;
};

// GLNs of one architecture (DIR/gln.gnw, gln.2.gnw, ...; see server/nn/ensemble.h; the committed
// two are trained by two recipes, scripts/train gln): an edge's probability is the mean of the
// members' softmaxes over the subgraph's edges. One member gives that member's softmax.
class LocalizerEnsemble {
 public:
  // Throws std::runtime_error naming a missing or bad file, a member past a missing one, or a
  // member that takes another input than the first.
  static std::shared_ptr<const LocalizerEnsemble> Load(const std::string& dir);
  // Throws std::invalid_argument when empty or when the members take different inputs.
  explicit LocalizerEnsemble(std::vector<std::shared_ptr<const GraphLocalizer>> members);
  const NetConfig& config() const { return members_.front()->config(); }
  size_t size() const { return members_.size(); }
  // The mean softmax over the edges of `g`, given the stack (config().stack frames, oldest first).
  Eigen::VectorXf Probabilities(const FeatureMap& stack, const LocalizerGraph& g) const;

 private:
  std::vector<std::shared_ptr<const GraphLocalizer>> members_;
};

// exp(x - max) / sum: the softmax of one subgraph's logits.
Eigen::VectorXf Softmax(const Eigen::VectorXf& logits);

}  // namespace gnbench
