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
  std::vector<int> node_kind;            // 0 room, 1 hallway, 2 open space
  std::vector<int> edge_kind;            // a Behavior
  std::vector<int> senders, receivers;   // per edge, indices into node_kind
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

}  // namespace gnbench
