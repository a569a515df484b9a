#include "server/nn/parity.h"

#include <cmath>
#include <stdexcept>

#include "server/nn/behavior_net.h"

namespace gnbench {

double FixtureParity(const std::string& weights, const std::string& fixture_path) {
  auto net = BehaviorNet::Load(weights);
  const WeightFile fx = WeightFile::Load(fixture_path);
  const NamedTensor& in = fx.Get("input");
  const NamedTensor& out = fx.Get("output");
  const NetConfig& c = net->config();
  const int plane = c.height * c.width;
  double err = 0, scale = 1e-12;
  auto compare = [&](const Eigen::Vector2f& y, size_t at) {
    if (at + 2 > out.data.size()) throw std::runtime_error(fixture_path + ": tensor 'output': too short");
    for (int k = 0; k < 2; ++k) {
      err = std::max(err, std::abs(static_cast<double>(y[k]) - out.data[at + k]));
      scale = std::max(scale, std::abs(static_cast<double>(out.data[at + k])));
    }
  };
  if (!net->recurrent()) {
    if (in.shape != std::vector<int64_t>{1, c.stack, c.height, c.width}) {
      throw std::runtime_error(fixture_path + ": tensor 'input': not a stack of the network's size");
    }
    FeatureMap x{c.stack, c.height, c.width, Eigen::Map<const RowMatrix>(in.data.data(), c.stack, plane)};
    compare(net->Forward(x), 0);
  } else {
    if (in.shape.size() != 5 || in.shape[0] != 1 || in.shape[2] != 1 || in.shape[3] != c.height || in.shape[4] != c.width) {
      throw std::runtime_error(fixture_path + ": tensor 'input': not a sequence of the network's size");
    }
    net->Reset();
    for (int t = 0; t < in.shape[1]; ++t) {
      FeatureMap x{1, c.height, c.width, Eigen::Map<const RowMatrix>(in.data.data() + static_cast<size_t>(t) * plane, 1, plane)};
      compare(net->Step(x), 2 * static_cast<size_t>(t));
    }
  }
  return err / scale;
}

}  // namespace gnbench
