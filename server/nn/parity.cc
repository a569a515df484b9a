#include "server/nn/parity.h"

#include <cmath>
#include <stdexcept>

#include "server/nn/behavior_net.h"
#include "server/nn/graph_localizer.h"
#include "server/nn/sequence_net.h"

namespace gnbench {

namespace {

struct MaxError {
  double err = 0, scale = 1e-12;
  void Add(double got, double want) {
    err = std::max(err, std::abs(got - want));
    scale = std::max(scale, std::abs(want));
  }
  double Relative() const { return err / scale; }
};

std::vector<int> Ints(const NamedTensor& t) {
  std::vector<int> v;
  for (float f : t.data) v.push_back(static_cast<int>(std::lround(f)));
  return v;
}

}  // namespace

double FixtureParity(const std::string& weights, const std::string& fixture_path) {
  auto net = BehaviorNet::Load(weights);
  const WeightFile fx = WeightFile::Load(fixture_path);
  const NamedTensor& in = fx.Get("input");
  const NamedTensor& out = fx.Get("output");
  const NetConfig& c = net->config();
  const int plane = c.height * c.width;
  MaxError m;
  auto compare = [&](const Eigen::Vector2f& y, size_t at) {
    if (at + 2 > out.data.size())
      throw std::runtime_error(fixture_path + ": tensor 'output': too short");
    for (int k = 0; k < 2; ++k) m.Add(y[k], out.data[at + k]);
  };
  if (!net->recurrent()) {
    if (in.shape != std::vector<int64_t>{1, c.stack, c.height, c.width}) {
      throw std::runtime_error(fixture_path +
                               ": tensor 'input': not a stack of the network's size");
    }
    FeatureMap x{c.stack, c.height, c.width,
                 Eigen::Map<const RowMatrix>(in.data.data(), c.stack, plane)};
    compare(net->Forward(x), 0);
  } else {
    if (in.shape.size() != 5 || in.shape[0] != 1 || in.shape[2] != 1 || in.shape[3] != c.height ||
        in.shape[4] != c.width) {
      throw std::runtime_error(fixture_path +
                               ": tensor 'input': not a sequence of the network's size");
    }
    net->Reset();
    for (int t = 0; t < in.shape[1]; ++t) {
      FeatureMap x{
          1, c.height, c.width,
          Eigen::Map<const RowMatrix>(in.data.data() + static_cast<size_t>(t) * plane, 1, plane)};
      compare(net->Step(x), 2 * static_cast<size_t>(t));
    }
  }
  return m.Relative();
}

double SequenceFixtureParity(const std::string& weights, const std::string& fixture_path) {
  auto net = SequenceNet::Load(weights);
  const WeightFile fx = WeightFile::Load(fixture_path);
  const NamedTensor& in = fx.Get("input");
  const NamedTensor& out = fx.Get("output");
  const NetConfig& c = net->config();
  const int plane = c.height * c.width;
  if (in.shape.size() != 5 || in.shape[0] != 1 || in.shape[2] != 1 || in.shape[3] != c.height ||
      in.shape[4] != c.width) {
    throw std::runtime_error(fixture_path +
                             ": tensor 'input': not a sequence of the network's size");
  }
  const int T = static_cast<int>(in.shape[1]);
  int behavior = -1, width = 1;
  net->Reset();
  if (net->kind() == "phasenet") {
    behavior = Ints(fx.Get("behavior")).at(0);
  } else {
    net->EncodePlan(Ints(fx.Get("plan")));
    width = kNumBehaviors;
  }
  if (out.data.size() != static_cast<size_t>(T) * width)
    throw std::runtime_error(fixture_path + ": tensor 'output': wrong size");
  MaxError m;
  for (int t = 0; t < T; ++t) {
    FeatureMap x{
        1, c.height, c.width,
        Eigen::Map<const RowMatrix>(in.data.data() + static_cast<size_t>(t) * plane, 1, plane)};
    const Eigen::VectorXf y = net->Step(x, behavior);
    for (int k = 0; k < width; ++k) m.Add(y[k], out.data[static_cast<size_t>(t) * width + k]);
  }
  return m.Relative();
}

double GlnFixtureParity(const std::string& weights, const std::string& fixture_path) {
  const auto gln = GraphLocalizer::Load(weights);
  const WeightFile fx = WeightFile::Load(fixture_path);
  LocalizerGraph g{Ints(fx.Get("node_kind")), Ints(fx.Get("edge_kind")), Ints(fx.Get("senders")),
                   Ints(fx.Get("receivers"))};
  const NetConfig& c = gln->config();
  const NamedTensor& s = fx.Get("stack", {1, c.stack, c.height, c.width});
  const FeatureMap stack{c.stack, c.height, c.width,
                         Eigen::Map<const RowMatrix>(s.data.data(), c.stack, c.height * c.width)};
  const Eigen::VectorXf logits = gln->Logits(stack, g);
  const std::vector<float>& ref = fx.Get("logits").data;
  if (logits.size() != static_cast<Eigen::Index>(ref.size()))
    throw std::runtime_error(fixture_path + ": tensor 'logits': wrong size");
  MaxError m;
  for (size_t k = 0; k < ref.size(); ++k) m.Add(logits[static_cast<Eigen::Index>(k)], ref[k]);
  return m.Relative();
}

}  // namespace gnbench
