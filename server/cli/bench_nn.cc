// bench_nn: milliseconds per forward pass of each behaviour network, one core, for every profile
// folder given (e.g. models/compact and build/nn_fixtures/paper); one LSTM step for tl, tr, s.
// With --parity, instead checks each network against its PyTorch fixture (exit 1 over 1e-4).
//
//   bench_nn --dir models/compact --dir build/nn_fixtures/paper [--reps N]
//   bench_nn --parity --dir DIR
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>

#include "server/nn/behavior_net.h"
#include "server/nn/parity.h"

using namespace gnbench;

int main(int argc, char** argv) {
  CLI::App app{"bench_nn: behaviour network inference cost"};
  std::vector<std::string> dirs;
  int reps = 50;
  bool parity = false;
  app.add_option("--dir", dirs, "folder of NAME.gnw files (repeatable)")->required();
  app.add_option("--reps", reps, "timed passes per network")->check(CLI::Range(1, 100000));
  app.add_flag("--parity", parity, "check against NAME.fixture.gnw instead of timing");
  CLI11_PARSE(app, argc, argv);
  const char* names[] = {"cf", "fd", "tl", "tr", "s"};
  try {
    if (parity) {
      int bad = 0;
      for (const auto& d : dirs) {
        for (const char* n : names) {
          const std::string w = d + "/" + n + ".gnw";
          if (!std::filesystem::exists(w)) continue;
          const double rel = FixtureParity(w, d + "/" + n + ".fixture.gnw");
          std::printf("%s %s: relative error %.2e%s\n", d.c_str(), n, rel, rel <= 1e-4 ? "" : "  OVER 1e-4");
          bad += rel > 1e-4;
        }
      }
      return bad ? 1 : 0;
    }
    std::printf("%-30s %-4s %-8s %12s %10s %10s\n", "folder", "net", "profile", "input", "median ms", "p95 ms");
    for (const auto& d : dirs) {
      for (const char* n : names) {
        const std::string w = d + "/" + n + ".gnw";
        if (!std::filesystem::exists(w)) continue;
        auto net = BehaviorNet::Load(w);
        const WeightFile header = WeightFile::Load(w);
        const NetConfig& c = net->config();
        std::mt19937 rng(1);
        std::uniform_real_distribution<float> u(0, 1);
        const int ch = net->recurrent() ? 1 : c.stack;
        FeatureMap x{ch, c.height, c.width, RowMatrix(ch, c.height * c.width)};
        for (int i = 0; i < x.data.size(); ++i) x.data.data()[i] = u(rng);
        std::vector<double> ms;
        for (int r = 0; r < reps + 3; ++r) {
          const auto t0 = std::chrono::steady_clock::now();
          const Eigen::Vector2f y = net->recurrent() ? net->Step(x) : net->Forward(x);
          const double dt = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
          if (r >= 3) ms.push_back(dt + 0 * y[0]);
        }
        std::sort(ms.begin(), ms.end());
        char input[64];
        std::snprintf(input, sizeof input, "%dx%dx%d", c.width, c.height, ch);
        std::printf("%-30s %-4s %-8s %12s %10.3f %10.3f\n", d.c_str(), n, header.profile().c_str(), input, ms[ms.size() / 2],
                    ms[ms.size() * 95 / 100]);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_nn: %s\n", e.what());
    return 2;
  }
  return 0;
}
