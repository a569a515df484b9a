#pragma once
// Graph network blocks (the GLN's, after the paper's Algorithm 1 and Battaglia et al.): with node
// features V, edge features E (sender s_k, receiver r_k) and a global feature u,
//   e'_k = phi_e([e_k, v_{r_k}, v_{s_k}, u])
//   v'_i = phi_v([sum of e'_k over the edges k received by i, v_i, u])
//   u'   = phi_u([sum_k e'_k, sum_i v'_i, u])
// each phi an MLP (linear layers, BatchNorm folded in at load, ReLU between, the last linear).
#include <vector>

#include "server/nn/layers.h"

namespace gnbench {

struct Graph {
  RowMatrix nodes;                      // N x dv
  RowMatrix edges;                      // M x de
  std::vector<int> senders, receivers;  // M each
  Eigen::VectorXf global;               // du
};

class Mlp {
 public:
  struct Layer {
    RowMatrix weight;  // out x in
    Eigen::VectorXf bias;
    bool relu = true;
  };
  Mlp() = default;
  explicit Mlp(std::vector<Layer> layers) : layers_(std::move(layers)) {}
  // PREFIX.layers.I.weight / .bias for I = 0.., with PREFIX.norms.I (BatchNorm1d) folded into
  // every layer but the last; ReLU after every layer but the last.
  static Mlp Load(const WeightFile& w, const std::string& prefix, const std::vector<int>& sizes,
                  float bn_eps = 1e-5f);
  // Rows are items: X is n x in, the result n x out.
  RowMatrix Forward(const RowMatrix& x) const;
  int in() const { return static_cast<int>(layers_.front().weight.cols()); }
  int out() const { return static_cast<int>(layers_.back().weight.rows()); }

 private:
  std::vector<Layer> layers_;
};

class GnBlock {
 public:
  GnBlock(Mlp edge, Mlp node, Mlp global)
      : edge_(std::move(edge)), node_(std::move(node)), global_(std::move(global)) {}
  // Throws std::invalid_argument when the graph's sizes do not fit the MLPs.
  Graph Forward(const Graph& g) const;

 private:
  Mlp edge_, node_, global_;
};

}  // namespace gnbench
