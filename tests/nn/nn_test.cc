// server/nn against PyTorch: each behaviour network of both profiles (random weights with
// randomised BatchNorm statistics, exported by scripts/nn/export_fixture.py) and the committed
// trained compact weights reproduce PyTorch's output on a fixed input within 1e-4 relative
// error; bad weight files are refused naming the tensor.
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "server/nn/behavior_net.h"
#include "server/nn/ensemble.h"
#include "server/nn/graph_localizer.h"
#include "server/nn/graph_net.h"
#include "server/nn/parity.h"
#include "server/nn/sequence_net.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

namespace fs = std::filesystem;

double Parity(const fs::path& weights, const fs::path& fixture) {
  return FixtureParity(weights.string(), fixture.string());
}

const char* kNets[] = {"cf", "fd", "tl", "tr", "s"};

TEST(BehaviorNet, RandomWeightsOfBothProfilesMatchPyTorch) {
  for (const char* profile : {"compact", "paper"}) {
    const fs::path dir = testing::BinaryDir() / "nn_fixtures" / profile;
    for (const char* n : kNets) {
      const double rel =
          Parity(dir / (std::string(n) + ".gnw"), dir / (std::string(n) + ".fixture.gnw"));
      std::printf("%s %s: relative error %.2e\n", profile, n, rel);
      EXPECT_LE(rel, 1e-4) << profile << " " << n;
    }
  }
}

TEST(BehaviorNet, CommittedCompactWeightsMatchPyTorch) {
  const fs::path dir = testing::SourceDir() / "models" / "compact";
  int found = 0;
  for (const char* n : kNets) {
    // NAME.gnw, then the ensemble's further members NAME.2.gnw, NAME.3.gnw, ... (each with its
    // fixture)
    for (int k = 1;; ++k) {
      const std::string stem = std::string(n) + (k == 1 ? "" : "." + std::to_string(k));
      const fs::path w = dir / (stem + ".gnw");
      if (!fs::exists(w)) break;
      found += k == 1;
      const double rel = Parity(w, dir / (stem + ".fixture.gnw"));
      std::printf("trained compact %s: relative error %.2e\n", stem.c_str(), rel);
      EXPECT_LE(rel, 1e-4) << stem;
    }
  }
  EXPECT_EQ(found, 5) << "models/compact should hold the five trained behaviour networks";
}

TEST(WeightFile, TruncatedOrCorruptedFilesNameTheTensor) {
  const fs::path src = testing::BinaryDir() / "nn_fixtures" / "compact" / "cf.gnw";
  const std::string bytes = testing::ReadFile(src);
  ASSERT_GT(bytes.size(), 1000u);
  testing::TempDir tmp;
  const fs::path cut = tmp.path() / "cut.gnw";
  std::ofstream(cut, std::ios::binary)
      << bytes.substr(0, bytes.size() - 100);  // into the last conv's weights
  try {
    WeightFile::Load(cut.string());
    FAIL() << "a truncated file loaded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(cut.string() + ": tensor 'cnn.head.weight': truncated"),
              std::string::npos)
        << e.what();
  }
  std::string flipped = bytes;
  flipped[bytes.size() - 8 - 100] ^=
      0x40;  // inside the last conv's weights (the bias is the last 8 bytes)
  const fs::path bad = tmp.path() / "bad.gnw";
  std::ofstream(bad, std::ios::binary) << flipped;
  try {
    WeightFile::Load(bad.string());
    FAIL() << "a corrupted file loaded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("tensor 'cnn.head.weight': checksum mismatch"),
              std::string::npos)
        << e.what();
  }
  const fs::path junk = tmp.path() / "junk.gnw";
  std::ofstream(junk, std::ios::binary) << "PK\x03\x04 not weights";
  EXPECT_THROW(WeightFile::Load(junk.string()), std::runtime_error);
  // The right file for the wrong network: shapes are checked by name.
  const WeightFile w = WeightFile::Load(src.string());
  try {
    w.Get("cnn.blocks.0.conv.weight", {16, 20, 5, 5});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "tensor 'cnn.blocks.0.conv.weight': shape [16,8,5,5], expected [16,20,5,5]"),
              std::string::npos)
        << e.what();
  }
}

// The agents keep an LSTM's state within its training windows (config.seq_len); a window of one
// frame in the header is refused naming the file and field.
TEST(BehaviorNet, AnLstmWindowOfOneFrameIsRefusedNamingTheField) {
  const fs::path src = testing::BinaryDir() / "nn_fixtures" / "compact" / "tl.gnw";
  std::string bytes = testing::ReadFile(src);
  EXPECT_EQ(BehaviorNet::Load(src.string())->config().seq_len, 20);
  const size_t at = bytes.find("\"seq_len\": 20");
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at, 13, "\"seq_len\":  1");  // same length: the header's size stays right
  testing::TempDir tmp;
  const fs::path bad = tmp.path() / "tl.gnw";
  std::ofstream(bad, std::ios::binary) << bytes;
  try {
    BehaviorNet::Load(bad.string());
    FAIL() << "a one-frame LSTM window loaded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string() + ": config: seq_len: 1 (0, or at least 2)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace gnbench

namespace gnbench {
namespace {

Mlp::Layer FixedLayer(int in, int out, double scale, bool relu) {
  Mlp::Layer l;
  l.weight.resize(out, in);
  l.bias.resize(out);
  for (int i = 0; i < out; ++i) {
    for (int j = 0; j < in; ++j)
      l.weight(i, j) =
          static_cast<float>(scale * ((i + 1) * 0.1 - 0.07 * j + 0.03 * ((i * j) % 3)));
    l.bias(i) = static_cast<float>(0.02 * i - 0.01);
  }
  l.relu = relu;
  return l;
}

// Plain loops: y = layer(x).
std::vector<double> Apply(const Mlp::Layer& l, const std::vector<double>& x) {
  std::vector<double> y(l.weight.rows());
  for (int i = 0; i < l.weight.rows(); ++i) {
    double s = l.bias(i);
    for (int j = 0; j < l.weight.cols(); ++j) s += l.weight(i, j) * x[j];
    y[i] = l.relu ? std::max(0.0, s) : s;
  }
  return y;
}

struct Toy {
  Graph g;
  std::vector<Mlp::Layer> e, v, u;  // the MLPs' layers
};

Toy MakeToy() {
  Toy t;
  t.g.nodes.resize(3, 2);
  t.g.nodes << 1, 0, 0, 1, 1, 1;
  t.g.edges.resize(4, 1);
  t.g.edges << 0.5, -1, 2, 1;
  t.g.senders = {0, 1, 2, 0};
  t.g.receivers = {1, 2, 0, 2};
  t.g.global = Eigen::VectorXf::Constant(1, 0.3f);
  t.e = {FixedLayer(6, 3, 1.0, true), FixedLayer(3, 2, 0.5, false)};
  t.v = {FixedLayer(5, 2, -0.8, false)};
  t.u = {FixedLayer(5, 1, 0.6, false)};
  return t;
}

TEST(GnBlock, AHandBuiltGraphGivesTheIndependentlyComputedOutputs) {
  const Toy t = MakeToy();
  const GnBlock block{Mlp(t.e), Mlp(t.v), Mlp(t.u)};
  const Graph out = block.Forward(t.g);
  // By hand: every edge, then every node from its received edges, then the global.
  std::vector<std::vector<double>> e2(4), v2(3);
  for (int k = 0; k < 4; ++k) {
    const int s = t.g.senders[k], r = t.g.receivers[k];
    std::vector<double> x = {t.g.edges(k, 0), t.g.nodes(r, 0), t.g.nodes(r, 1),
                             t.g.nodes(s, 0), t.g.nodes(s, 1), 0.3};
    e2[k] = Apply(t.e[1], Apply(t.e[0], x));
  }
  std::vector<double> esum(2, 0.0), vsum(2, 0.0);
  for (int i = 0; i < 3; ++i) {
    std::vector<double> agg(2, 0.0);
    for (int k = 0; k < 4; ++k) {
      if (t.g.receivers[k] == i) agg[0] += e2[k][0], agg[1] += e2[k][1];
    }
    v2[i] = Apply(t.v[0], {agg[0], agg[1], t.g.nodes(i, 0), t.g.nodes(i, 1), 0.3});
    vsum[0] += v2[i][0];
    vsum[1] += v2[i][1];
  }
  for (int k = 0; k < 4; ++k) esum[0] += e2[k][0], esum[1] += e2[k][1];
  const std::vector<double> u2 = Apply(t.u[0], {esum[0], esum[1], vsum[0], vsum[1], 0.3});
  for (int k = 0; k < 4; ++k) {
    for (int c = 0; c < 2; ++c) EXPECT_NEAR(out.edges(k, c), e2[k][c], 1e-5) << "edge " << k;
  }
  for (int i = 0; i < 3; ++i) {
    for (int c = 0; c < 2; ++c) EXPECT_NEAR(out.nodes(i, c), v2[i][c], 1e-5) << "node " << i;
  }
  EXPECT_NEAR(out.global(0), u2[0], 1e-5);
  // Node 1 receives only edge 0, node 2 edges 1 and 3: the aggregation is per receiver.
  EXPECT_NE(out.nodes(1, 0), out.nodes(2, 0));
}

TEST(GnBlock, PermutingNodesAndEdgesPermutesTheOutputs) {
  const Toy t = MakeToy();
  const GnBlock block{Mlp(t.e), Mlp(t.v), Mlp(t.u)};
  const Graph a = block.Forward(t.g);
  const std::vector<int> node_to = {2, 0, 1};     // old node i becomes node node_to[i]
  const std::vector<int> edge_to = {3, 1, 0, 2};  // old edge k becomes edge edge_to[k]
  Graph p = t.g;
  for (int i = 0; i < 3; ++i) p.nodes.row(node_to[i]) = t.g.nodes.row(i);
  for (int k = 0; k < 4; ++k) {
    p.edges.row(edge_to[k]) = t.g.edges.row(k);
    p.senders[edge_to[k]] = node_to[t.g.senders[k]];
    p.receivers[edge_to[k]] = node_to[t.g.receivers[k]];
  }
  const Graph b = block.Forward(p);
  for (int k = 0; k < 4; ++k) {
    for (int c = 0; c < 2; ++c)
      EXPECT_NEAR(b.edges(edge_to[k], c), a.edges(k, c), 1e-6) << "edge " << k;
  }
  for (int i = 0; i < 3; ++i) {
    for (int c = 0; c < 2; ++c)
      EXPECT_NEAR(b.nodes(node_to[i], c), a.nodes(i, c), 1e-6) << "node " << i;
  }
  EXPECT_NEAR(b.global(0), a.global(0), 1e-6);
  // A graph whose edge names a missing node is refused.
  p.receivers[0] = 7;
  EXPECT_THROW(block.Forward(p), std::invalid_argument);
}

}  // namespace
}  // namespace gnbench

namespace gnbench {
namespace {

// A .gnw written here, in the documented format, with a BatchNorm between two linear layers.
void WriteGnw(const std::filesystem::path& path,
              const std::vector<std::pair<std::string, std::vector<float>>>& tensors,
              const std::vector<std::vector<int64_t>>& shapes) {
  nlohmann::json h;
  h["network"] = "mlp";
  h["kind"] = "test";
  std::string data;
  for (size_t i = 0; i < tensors.size(); ++i) {
    const std::string bytes(reinterpret_cast<const char*>(tensors[i].second.data()),
                            tensors[i].second.size() * 4);
    h["tensors"].push_back(
        {{"name", tensors[i].first},
         {"shape", shapes[i]},
         {"offset", data.size()},
         {"crc32", crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), bytes.size())}});
    data += bytes;
  }
  const std::string header = h.dump();
  std::ofstream out(path, std::ios::binary);
  const uint32_t n = static_cast<uint32_t>(header.size());
  out << "GNBNNW1\n";
  out.write(reinterpret_cast<const char*>(&n), 4);
  out << header << data;
}

TEST(Mlp, LoadFoldsBatchNormBetweenLayers) {
  testing::TempDir tmp;
  const auto path = tmp.path() / "mlp.gnw";
  const std::vector<float> w0 = {1, -2, 0.5f, 3, 0, 1}, b0 = {0.1f, -0.2f, 0.3f};  // 3 x 2
  const std::vector<float> g = {1.5f, 0.5f, 2}, beta = {0, 0.1f, -0.1f}, mean = {0.2f, -0.1f, 0},
                           var = {1, 4, 0.25f};
  const std::vector<float> w1 = {1, 1, -1}, b1 = {0.05f};  // 1 x 3
  WriteGnw(path,
           {{"m.layers.0.weight", w0},
            {"m.layers.0.bias", b0},
            {"m.norms.0.weight", g},
            {"m.norms.0.bias", beta},
            {"m.norms.0.running_mean", mean},
            {"m.norms.0.running_var", var},
            {"m.layers.1.weight", w1},
            {"m.layers.1.bias", b1}},
           {{3, 2}, {3}, {3}, {3}, {3}, {3}, {1, 3}, {1}});
  const Mlp mlp = Mlp::Load(WeightFile::Load(path.string()), "m", {2, 3, 1});
  RowMatrix x(1, 2);
  x << 0.7f, -0.4f;
  double y = b1[0];
  for (int i = 0; i < 3; ++i) {
    double z = b0[i] + w0[2 * i] * 0.7 + w0[2 * i + 1] * -0.4;
    z = (z - mean[i]) / std::sqrt(var[i] + 1e-5) * g[i] + beta[i];
    y += w1[i] * std::max(0.0, z);
  }
  EXPECT_NEAR(mlp.Forward(x)(0, 0), y, 1e-5);
  EXPECT_EQ(mlp.in(), 2);
  EXPECT_EQ(mlp.out(), 1);
  EXPECT_THROW(Mlp::Load(WeightFile::Load(path.string()), "m", {2, 4, 1}),
               std::runtime_error);  // shape named
}

}  // namespace
}  // namespace gnbench

namespace gnbench {
namespace {

TEST(GraphLocalizer, RandomWeightsOfBothProfilesMatchPyTorchOnAFixedSubgraph) {
  for (const char* profile : {"gln_compact", "gln_paper"}) {
    const auto dir = testing::BinaryDir() / "nn_fixtures" / profile;
    const double rel =
        GlnFixtureParity((dir / "gln.gnw").string(), (dir / "gln.fixture.gnw").string());
    std::printf("%s: relative error %.2e over the edge logits\n", profile, rel);
    EXPECT_LE(rel, 1e-4) << profile;
  }
}

// Every member of the committed ensemble (gln.gnw, gln.2.gnw, ...).
TEST(GraphLocalizer, CommittedCompactWeightsMatchPyTorchOnACropOfARealMap) {
  const auto dir = testing::SourceDir() / "models" / "compact";
  for (const std::string& w : EnsembleMemberPaths(dir.string(), "gln")) {
    const double rel = GlnFixtureParity(w, w.substr(0, w.size() - 4) + ".fixture.gnw");
    std::printf("trained compact %s: relative error %.2e\n", w.c_str(), rel);
    EXPECT_LE(rel, 1e-4) << w;
  }
}

// An ensemble's edge probabilities are the mean of its members' softmaxes (each computed here in
// double from the member's own logits); Load takes gln.gnw, gln.2.gnw, ... in order and refuses a
// member past a missing one, or one that takes another input, naming the file.
TEST(LocalizerEnsemble, MeanOfTheMembersSoftmaxesAndItsMembersChecked) {
  const fs::path trained = testing::SourceDir() / "models" / "compact" / "gln.gnw";
  const fs::path random = testing::BinaryDir() / "nn_fixtures" / "gln_compact" / "gln.gnw";
  const fs::path paper = testing::BinaryDir() / "nn_fixtures" / "gln_paper" / "gln.gnw";
  testing::TempDir tmp;
  fs::copy_file(trained, tmp.path() / "gln.gnw");
  fs::copy_file(random, tmp.path() / "gln.2.gnw");
  const auto ensemble = LocalizerEnsemble::Load(tmp.path().string());
  ASSERT_EQ(ensemble->size(), 2u);
  const auto a = GraphLocalizer::Load(trained.string()), b = GraphLocalizer::Load(random.string());
  const NetConfig& c = ensemble->config();
  FeatureMap stack;
  stack.channels = c.stack;
  stack.height = c.height;
  stack.width = c.width;
  stack.data.resize(c.stack, c.height * c.width);
  for (Eigen::Index i = 0; i < stack.data.size(); ++i)
    stack.data.data()[i] = static_cast<float>((i * 7919) % 1000) / 1000.0f;
  // Three nodes (room, hallway, hallway), four edges (fd, tl, tr, cf).
  const LocalizerGraph g{{0, 1, 1}, {1, 2, 3, 0}, {0, 1, 1, 2}, {1, 0, 2, 1}};
  const Eigen::VectorXf p = ensemble->Probabilities(stack, g);
  ASSERT_EQ(p.size(), 4);
  const auto softmax = [](const Eigen::VectorXf& l) {
    Eigen::VectorXd e = (l.cast<double>().array() - l.cast<double>().maxCoeff()).exp().matrix();
    return Eigen::VectorXd(e / e.sum());
  };
  const Eigen::VectorXd pa = softmax(a->Logits(stack, g)), pb = softmax(b->Logits(stack, g));
  EXPECT_GT((pa - pb).cwiseAbs().maxCoeff(), 1e-3)
      << "the two members should disagree for the mean to be checked";
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(p[k], (pa[k] + pb[k]) / 2, 1e-6) << "edge " << k;
  EXPECT_NEAR(p.sum(), 1.0f, 1e-5);
  const auto refused = [&](const std::string& what) {
    try {
      LocalizerEnsemble::Load(tmp.path().string());
      ADD_FAILURE() << "loaded an ensemble with " << what;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  fs::copy_file(trained, tmp.path() / "gln.4.gnw");
  refused((tmp.path() / "gln.4.gnw").string() + ": ensemble member 4 without member 3 (" +
          (tmp.path() / "gln.3.gnw").string() + ")");
  fs::remove(tmp.path() / "gln.4.gnw");
  fs::copy_file(paper, tmp.path() / "gln.3.gnw");
  refused((tmp.path() / "gln.3.gnw").string() + ": an ensemble member must take the input of");
}

TEST(SequenceNet, RandomAndTrainedBaselinesMatchPyTorch) {
  const fs::path dirs[] = {testing::BinaryDir() / "nn_fixtures" / "compact",
                           testing::BinaryDir() / "nn_fixtures" / "paper",
                           testing::SourceDir() / "models" / "compact"};
  for (const fs::path& dir : dirs) {
    for (const char* n : {"phasenet", "behavrnn"}) {
      const double rel = SequenceFixtureParity((dir / (std::string(n) + ".gnw")).string(),
                                               (dir / (std::string(n) + ".fixture.gnw")).string());
      std::printf("%s %s: relative error %.2e\n", dir.string().c_str(), n, rel);
      EXPECT_LE(rel, 1e-4) << dir << " " << n;
    }
  }
}

TEST(SequenceNet, RefusesAFileOfAnotherKindNamingIt) {
  const fs::path w = testing::BinaryDir() / "nn_fixtures" / "compact" / "cf.gnw";
  try {
    SequenceNet::Load(w.string());
    FAIL() << "a behaviour network loaded as a baseline";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cf.gnw: kind: 'cnn' is not a baseline network"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace gnbench
