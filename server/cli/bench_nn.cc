// bench_nn: milliseconds per forward pass of each behaviour network, one core, for every profile
// folder given (e.g. models/compact and build/nn_fixtures/paper); one LSTM step for tl, tr, s,
// phasenet and behavrnn; the GLN (gln.gnw) on a 24-node, 40-edge subgraph (larger than the
// crops of the shared areas, whose median is about 14 nodes); and per profile the network part of
// one graphnav_pf step, GLN + cf.
// With --parity, instead checks each network against its PyTorch fixture (exit 1 over 1e-4).
//
//   bench_nn --dir models/compact --dir build/nn_fixtures/paper [--reps N]
//   bench_nn --parity --dir DIR
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>

#include "server/nn/behavior_net.h"
#include "server/nn/ensemble.h"
#include "server/nn/graph_localizer.h"
#include "server/nn/parity.h"
#include "server/nn/sequence_net.h"

using namespace gnbench;

namespace {

FeatureMap Random(int channels, int height, int width) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0, 1);
  FeatureMap x{channels, height, width, RowMatrix(channels, height * width)};
  for (int i = 0; i < x.data.size(); ++i) x.data.data()[i] = u(rng);
  return x;
}

// Milliseconds of `reps` calls after 3 warm-up calls, sorted.
template <typename F>
std::vector<double> Time(int reps, F f) {
  std::vector<double> ms;
  volatile float sink = 0;
  for (int r = 0; r < reps + 3; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    sink = sink + f();
    const double dt =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (r >= 3) ms.push_back(dt);
  }
  std::sort(ms.begin(), ms.end());
  return ms;
}

std::string Size(int w, int h, int c) {
  return std::to_string(w) + "x" + std::to_string(h) + "x" + std::to_string(c);
}

constexpr const char* kBehaviors[] = {"cf", "fd", "tl", "tr", "s"};

// Each network of each folder against its PyTorch fixture; the count over 1e-4.
int Parity(const std::vector<std::string>& dirs) {
  int bad = 0;
  for (const auto& d : dirs) {
    const auto check = [&](const std::string& w, double rel) {
      const std::string stem = std::filesystem::path(w).stem().string();
      std::printf("%s %s: relative error %.2e%s\n", d.c_str(), stem.c_str(), rel,
                  rel <= 1e-4 ? "" : "  OVER 1e-4");
      bad += rel > 1e-4;
    };
    const auto fixture = [](const std::string& w) {
      return w.substr(0, w.size() - 4) + ".fixture.gnw";
    };
    for (const char* n : kBehaviors) {  // NAME.gnw, then an ensemble's NAME.2.gnw, NAME.3.gnw, ...
      if (!std::filesystem::exists(d + "/" + n + ".gnw")) continue;
      for (const std::string& w : EnsembleMemberPaths(d, n)) check(w, FixtureParity(w, fixture(w)));
    }
    for (const char* n : {"phasenet", "behavrnn"}) {
      const std::string w = d + "/" + n + ".gnw";
      if (std::filesystem::exists(w)) check(w, SequenceFixtureParity(w, fixture(w)));
    }
    if (std::filesystem::exists(d + "/gln.gnw")) {
      for (const std::string& w : EnsembleMemberPaths(d, "gln"))
        check(w, GlnFixtureParity(w, fixture(w)));
    }
  }
  return bad;
}

// One row per behaviour network of the folder; cf's median by profile.
void TimeBehaviors(const std::string& d, int reps, std::map<std::string, double>& cf_ms) {
  for (const char* n : kBehaviors) {
    const std::string w = d + "/" + n + ".gnw";
    if (!std::filesystem::exists(w)) continue;
    auto net = BehaviorNet::Load(w);
    const WeightFile header = WeightFile::Load(w);
    const NetConfig& c = net->config();
    const int ch = net->recurrent() ? 1 : c.stack;
    const FeatureMap x = Random(ch, c.height, c.width);
    const auto ms =
        Time(reps, [&] { return (net->recurrent() ? net->Step(x) : net->Forward(x))[0]; });
    std::printf("%-30s %-4s %-8s %12s %10.3f %10.3f\n", d.c_str(), n, header.profile().c_str(),
                Size(c.width, c.height, ch).c_str(), ms[ms.size() / 2], ms[ms.size() * 95 / 100]);
    if (std::string(n) == "cf") cf_ms[header.profile()] = ms[ms.size() / 2];
  }
}

void TimeSequences(const std::string& d, int reps) {
  for (const char* n : {"phasenet", "behavrnn"}) {
    const std::string w = d + "/" + n + ".gnw";
    if (!std::filesystem::exists(w)) continue;
    auto net = SequenceNet::Load(w);
    const NetConfig& c = net->config();
    const FeatureMap x = Random(1, c.height, c.width);
    if (net->kind() == "behavrnn") net->EncodePlan({0, 2, 0, 1});
    const auto ms = Time(reps, [&] { return net->Step(x, 0)[0]; });
    std::printf("%-30s %-8s %-8s %12s %10.3f %10.3f\n", d.c_str(), n,
                WeightFile::Load(w).profile().c_str(), Size(c.width, c.height, 1).c_str(),
                ms[ms.size() / 2], ms[ms.size() * 95 / 100]);
  }
}

// The GLN on a 24-node, 40-edge subgraph; its median by profile.
void TimeGln(const std::string& d, int reps, std::map<std::string, double>& gln_ms) {
  const std::string g = d + "/gln.gnw";
  if (!std::filesystem::exists(g)) return;
  auto gln = GraphLocalizer::Load(g);
  const NetConfig& c = gln->config();
  const FeatureMap x = Random(c.stack, c.height, c.width);
  LocalizerGraph lg;
  for (int i = 0; i < 24; ++i) lg.node_kind.push_back(i % 3);
  for (int k = 0; k < 40; ++k) {
    lg.edge_kind.push_back(k % 5);
    lg.senders.push_back(k % 24);
    lg.receivers.push_back((k * 7 + 1) % 24);
  }
  const auto ms = Time(reps, [&] { return gln->Logits(x, lg)[0]; });
  const std::string profile = WeightFile::Load(g).profile();
  std::printf("%-30s %-8s %-8s %12s %10.3f %10.3f\n", d.c_str(), "gln", profile.c_str(),
              Size(c.width, c.height, c.stack).c_str(), ms[ms.size() / 2],
              ms[ms.size() * 95 / 100]);
  gln_ms[profile] = ms[ms.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_nn: behaviour network inference cost"};
  std::vector<std::string> dirs;
  int reps = 50;
  bool parity = false;
  app.add_option("--dir", dirs, "folder of NAME.gnw files (repeatable)")->required();
  app.add_option("--reps", reps, "timed passes per network")->check(CLI::Range(1, 100000));
  app.add_flag("--parity", parity, "check against NAME.fixture.gnw instead of timing");
  CLI11_PARSE(app, argc, argv);
  try {
    if (parity) return Parity(dirs) ? 1 : 0;
    std::map<std::string, double> cf_ms, gln_ms;
    std::printf("%-30s %-4s %-8s %12s %10s %10s\n", "folder", "net", "profile", "input",
                "median ms", "p95 ms");
    for (const auto& d : dirs) {
      TimeBehaviors(d, reps, cf_ms);
      TimeSequences(d, reps);
      TimeGln(d, reps, gln_ms);
    }
    for (const auto& [profile, g] : gln_ms) {
      if (cf_ms.count(profile))
        std::printf("graphnav_pf step, %s profile (gln + cf medians): %.3f ms\n", profile.c_str(),
                    g + cf_ms[profile]);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_nn: %s\n", e.what());
    return 2;
  }
  return 0;
}
