#include "server/nn/graph_net.h"

#include <stdexcept>

namespace gnbench {

Mlp Mlp::Load(const WeightFile& w, const std::string& prefix, const std::vector<int>& sizes,
              float bn_eps) {
  std::vector<Layer> layers;
  for (size_t i = 0; i + 1 < sizes.size(); ++i) {
    const std::string p = prefix + ".layers." + std::to_string(i);
    const NamedTensor& wt = w.Get(p + ".weight", {sizes[i + 1], sizes[i]});
    const NamedTensor& bt = w.Get(p + ".bias", {sizes[i + 1]});
    Layer l;
    l.weight = Eigen::Map<const RowMatrix>(wt.data.data(), sizes[i + 1], sizes[i]);
    l.bias = Eigen::Map<const Eigen::VectorXf>(bt.data.data(), sizes[i + 1]);
    l.relu = i + 2 < sizes.size();
    const std::string bn = prefix + ".norms." + std::to_string(i);
    if (l.relu && w.Has(bn + ".weight")) {
      auto vec = [&](const char* n) {
        const NamedTensor& t = w.Get(bn + "." + n, {sizes[i + 1]});
        return Eigen::Map<const Eigen::VectorXf>(t.data.data(), sizes[i + 1]).eval();
      };
      const Eigen::VectorXf scale =
          vec("weight").array() / (vec("running_var").array() + bn_eps).sqrt();
      l.weight = scale.asDiagonal() * l.weight;
      l.bias =
          ((l.bias - vec("running_mean")).array() * scale.array() + vec("bias").array()).matrix();
    }
    layers.push_back(std::move(l));
  }
  return Mlp(std::move(layers));
}

RowMatrix Mlp::Forward(const RowMatrix& x) const {
  RowMatrix y = x;
  for (const Layer& l : layers_) {
    if (y.cols() != l.weight.cols())
      throw std::invalid_argument("mlp: input width does not match the layer");
    RowMatrix z = y * l.weight.transpose();
    z.rowwise() += l.bias.transpose();
    y = l.relu ? RowMatrix(z.cwiseMax(0.0f)) : z;
  }
  return y;
}

Graph GnBlock::Forward(const Graph& g) const {
  const Eigen::Index n = g.nodes.rows(), m = g.edges.rows();
  if (static_cast<Eigen::Index>(g.senders.size()) != m ||
      static_cast<Eigen::Index>(g.receivers.size()) != m) {
    throw std::invalid_argument("graph: one sender and one receiver per edge");
  }
  const Eigen::Index du = g.global.size(), dv = g.nodes.cols(), de = g.edges.cols();
  // Edge update.
  RowMatrix ein(m, de + 2 * dv + du);
  for (Eigen::Index k = 0; k < m; ++k) {
    if (g.senders[k] < 0 || g.senders[k] >= n || g.receivers[k] < 0 || g.receivers[k] >= n) {
      throw std::invalid_argument("graph: edge " + std::to_string(k) +
                                  " names a node out of range");
    }
    ein.row(k) << g.edges.row(k), g.nodes.row(g.receivers[k]), g.nodes.row(g.senders[k]),
        g.global.transpose();
  }
  Graph out;
  out.senders = g.senders;
  out.receivers = g.receivers;
  out.edges = edge_.Forward(ein);
  // Node update: the sum of each node's incoming updated edges.
  RowMatrix agg = RowMatrix::Zero(n, out.edges.cols());
  for (Eigen::Index k = 0; k < m; ++k) agg.row(g.receivers[k]) += out.edges.row(k);
  RowMatrix vin(n, agg.cols() + dv + du);
  for (Eigen::Index i = 0; i < n; ++i)
    vin.row(i) << agg.row(i), g.nodes.row(i), g.global.transpose();
  out.nodes = node_.Forward(vin);
  // Global update.
  RowMatrix uin(1, out.edges.cols() + out.nodes.cols() + du);
  uin << out.edges.colwise().sum(), out.nodes.colwise().sum(), g.global.transpose();
  out.global = global_.Forward(uin).row(0).transpose();
  return out;
}

}  // namespace gnbench
