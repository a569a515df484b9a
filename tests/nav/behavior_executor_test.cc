// The behaviour executor: LSTM behaviours within their training windows, ensembles, burn-in.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "server/agents/builtin.h"
#include "server/agents/relabel_agent.h"
#include "server/area/bundle.h"
#include "server/eval/executor.h"
#include "server/eval/report.h"
#include "server/expert/expert_agent.h"
#include "server/nav/graphnav_agent.h"
#include "server/nav/gtl_agent.h"
#include "server/nav/particle_filter.h"
#include "server/nav/subgraph.h"
#include "server/nn/sequence_net.h"
#include "tests/support/episodes.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

// tl's command at each of `steps` steps of one long turn on a synthetic sequence of frames (after
// `lead` steps of cf), and what each of its members gives there run as it learnt (a fresh copy
// over the frames of the earliest 20-frame window, started at the run's start and every 10 frames
// after it, that still holds the step, primed with the member's burn_in frames before the window,
// the first frame repeated before the episode's start), and what one state kept from the turn's
// start gives (the first member); how many frames the executor's LSTM members encoded.
struct TurnRun {
  long encodes = 0;
  std::vector<BehaviorExecutor::Command> got;
  std::vector<std::vector<Eigen::Vector2f>> windowed;  // [member][step of the turn]
  std::vector<Eigen::Vector2f> one_state;
};

TurnRun RunLongTurn(const BehaviorNets& nets, int steps, int lead = 0) {
  const auto& tl = nets.nets[static_cast<int>(Behavior::kTurnLeft)];
  const NetConfig& c = tl[0]->config();
  BehaviorExecutor executor(nets);
  executor.Reset();
  std::vector<FeatureMap> frames;
  TurnRun r;
  for (int k = 0; k < lead + steps; ++k) {
    DepthImage d;
    d.Resize(c.width, c.height);
    for (int v = 0; v < c.height; ++v) {
      for (int u = 0; u < c.width; ++u)
        d.at(u, v) = 0.4f + 2.5f * (0.5f + 0.5f * std::sin(0.11f * u + 0.07f * v + 0.3f * k));
    }
    executor.Push(d);
    frames.push_back(executor.frame());
    if (k < lead) {
      executor.Run(static_cast<int>(Behavior::kCorridorFollow));
    } else {
      r.got.push_back(executor.Run(static_cast<int>(Behavior::kTurnLeft)));
    }
  }
  r.encodes = executor.encodes();
  for (const auto& member : tl) {
    std::vector<Eigen::Vector2f> w;
    for (int k = 0; k < steps; ++k) {
      int start = 0;
      while (k - start >= c.seq_len) start += c.seq_len / 2;
      BehaviorNet fresh(*member);
      fresh.Reset();
      for (int j = lead + start - member->config().burn_in; j < lead + start; ++j)
        fresh.Step(frames[std::max(j, 0)]);
      Eigen::Vector2f want = Eigen::Vector2f::Zero();
      for (int j = start; j <= k; ++j) want = fresh.Step(frames[lead + j]);
      w.push_back(want);
    }
    r.windowed.push_back(std::move(w));
  }
  BehaviorNet one(*tl[0]);
  one.Reset();
  for (int k = 0; k < steps; ++k) r.one_state.push_back(one.Step(frames[lead + k]));
  return r;
}

// The executor's command is the mean of the members' windowed commands, capped like the robot.
void ExpectMeanOfWindowedMembers(const TurnRun& r) {
  for (std::size_t k = 0; k < r.got.size(); ++k) {
    Eigen::Vector2f want = Eigen::Vector2f::Zero();
    for (const auto& w : r.windowed) want += w[k];
    want /= static_cast<float>(r.windowed.size());
    EXPECT_NEAR(r.got[k].v, std::clamp(static_cast<double>(want[0]), -0.5, 0.5), 1e-5)
        << "step " << k;
    EXPECT_NEAR(r.got[k].w, std::clamp(static_cast<double>(want[1]), -1.5, 1.5), 1e-5)
        << "step " << k;
  }
}

// The committed tl learnt from 20-frame windows starting at a run's start and every 10 frames
// after it, each from a zero state. At every step of a long turn the executor's command is what a
// fresh copy of tl gives over the frames of the earliest such window that still holds the step;
// one state kept from the turn's start would differ once the turn runs past 20 steps.
TEST(BehaviorExecutor, AnLstmBehaviourRunsWithinItsTrainingWindows) {
  const BehaviorNets nets = BehaviorNets::Load(DefaultModelsDir());
  ASSERT_EQ(nets.nets[static_cast<int>(Behavior::kTurnLeft)][0]->config().seq_len, 20);
  const int steps = 57;
  const TurnRun r = RunLongTurn(nets, steps);
  ExpectMeanOfWindowedMembers(r);
  // Each member's CNN encodes each frame once: the restarts every 10 steps are primed with the
  // encodings already made (the turn starts the episode, so its burn-in is the first frame's).
  EXPECT_EQ(r.encodes,
            steps * static_cast<long>(nets.nets[static_cast<int>(Behavior::kTurnLeft)].size()));
  int differs = 0;
  for (int k = 20; k < steps; ++k) {
    if (std::abs(r.one_state[k][1] - r.windowed[0][k][1]) > 1e-3) ++differs;
  }
  EXPECT_GT(differs, 0) << "one state from the turn's start gave the same commands: the test "
                           "cannot tell the two apart";
}

// A behaviour with a second member (tl.2.gnw: a tl of the same input with other weights) runs
// both, each in its windows, and commands their mean, which is neither member's alone.
TEST(BehaviorExecutor, AnEnsembleCommandsTheMeanOfItsMembers) {
  testing::TempDir tmp;
  for (const auto& e : std::filesystem::directory_iterator(DefaultModelsDir())) {
    if (e.path().extension() == ".gnw")
      std::filesystem::copy_file(e.path(), tmp.path() / e.path().filename());
  }
  const int k = static_cast<int>(
      BehaviorNets::Load(tmp.path().string()).nets[static_cast<int>(Behavior::kTurnLeft)].size());
  std::filesystem::copy_file(testing::BinaryDir() / "nn_fixtures" / "compact" / "tl.gnw",
                             tmp.path() / ("tl." + std::to_string(k + 1) + ".gnw"));
  const BehaviorNets nets = BehaviorNets::Load(tmp.path().string());
  ASSERT_EQ(static_cast<int>(nets.nets[static_cast<int>(Behavior::kTurnLeft)].size()), k + 1);
  const TurnRun r = RunLongTurn(nets, 33);
  ExpectMeanOfWindowedMembers(r);
  int apart = 0;
  for (std::size_t s = 0; s < r.got.size(); ++s) {
    if (std::abs(r.windowed.back()[s][1] - r.windowed[0][s][1]) > 1e-3) ++apart;
  }
  EXPECT_GT(apart, 0) << "the members agree everywhere: the test cannot tell a mean from either";
  // A member past a missing one is refused, naming both, rather than left out.
  std::filesystem::copy_file(tmp.path() / "tl.gnw",
                             tmp.path() / ("tl." + std::to_string(k + 3) + ".gnw"));
  try {
    BehaviorNets::Load(tmp.path().string());
    FAIL() << "a member past a missing one was accepted";
  } catch (const std::runtime_error& e) {
    const std::string want = "tl." + std::to_string(k + 3) + ".gnw: ensemble member " +
                             std::to_string(k + 3) + " without member " + std::to_string(k + 2);
    EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
  }
  std::filesystem::remove(tmp.path() / ("tl." + std::to_string(k + 3) + ".gnw"));
  // A member of another input (the paper profile's tl) is refused, naming the file.
  std::filesystem::copy_file(testing::BinaryDir() / "nn_fixtures" / "paper" / "tl.gnw",
                             tmp.path() / ("tl." + std::to_string(k + 2) + ".gnw"));
  try {
    BehaviorNets::Load(tmp.path().string());
    FAIL() << "a paper-profile member was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("tl." + std::to_string(k + 2) +
                                         ".gnw: an ensemble member must take the input of"),
              std::string::npos)
        << e.what();
  }
}

// A copy of the weight file `src` at `dst` with its header's config.KEY set to `value`.
void WriteWithConfig(const std::filesystem::path& src, const std::filesystem::path& dst,
                     const std::string& key, int value) {
  const std::string bytes = testing::ReadFile(src);
  uint32_t n = 0;
  std::memcpy(&n, bytes.data() + 8, 4);  // after "GNBNNW1\n"
  nlohmann::json h = nlohmann::json::parse(bytes.substr(12, n));
  h["config"][key] = value;
  const std::string header = h.dump();
  const uint32_t m = static_cast<uint32_t>(header.size());
  std::ofstream out(dst, std::ios::binary);
  out.write(bytes.data(), 8);
  out.write(reinterpret_cast<const char*>(&m), 4);
  out << header << bytes.substr(12 + n);
}

// A tl whose header says burn_in 3 (it learnt with the 3 frames before each window run first)
// starts each window primed with the 3 frames before it: after 7 steps of cf, the turn's first
// window with cf's last frames, its later ones with the turn's own. Its commands differ from the
// same weights unprimed, so the test tells the two apart. A burn-in longer than cf's stack primes
// from the frames it needs; one longer than the training windows (seq_len), on a stack network, or
// a negative one is refused naming the file.
TEST(BehaviorExecutor, ABurnInPrimesARestartedLstmWithTheFramesBefore) {
  testing::TempDir tmp;
  for (const auto& e : std::filesystem::directory_iterator(DefaultModelsDir())) {
    const std::string f = e.path().filename().string();
    if (e.path().extension() == ".gnw" && f.rfind("tl.", 0) != 0)
      std::filesystem::copy_file(e.path(), tmp.path() / f);
  }
  WriteWithConfig(DefaultModelsDir() + "/tl.gnw", tmp.path() / "tl.gnw", "burn_in",
                  0);  // the committed tl has one
  const BehaviorNets plain = BehaviorNets::Load(tmp.path().string());
  ASSERT_EQ(plain.nets[static_cast<int>(Behavior::kTurnLeft)][0]->config().burn_in, 0);
  WriteWithConfig(DefaultModelsDir() + "/tl.gnw", tmp.path() / "tl.gnw", "burn_in", 3);
  const BehaviorNets primed = BehaviorNets::Load(tmp.path().string());
  ASSERT_EQ(primed.nets[static_cast<int>(Behavior::kTurnLeft)].size(), 1u);
  ASSERT_EQ(primed.nets[static_cast<int>(Behavior::kTurnLeft)][0]->config().burn_in, 3);
  const TurnRun r = RunLongTurn(primed, 33, 7);
  ExpectMeanOfWindowedMembers(r);
  const TurnRun u = RunLongTurn(plain, 33, 7);
  ExpectMeanOfWindowedMembers(u);
  // The primed turn's CNN encodes cf's last 3 frames once, when the turn starts, then each frame of
  // the turn once; the later windows' burn-in frames are the turn's own, encoded already.
  EXPECT_EQ(r.encodes, 3 + 33);
  EXPECT_EQ(u.encodes, 33);
  for (int k : {0, 10, 20, 30}) {  // each window's first step
    EXPECT_GT(std::abs(r.got[k].w - u.got[k].w) + std::abs(r.got[k].v - u.got[k].v), 1e-4)
        << "step " << k;
  }
  // A burn-in longer than cf's stack: the executor keeps the frames it needs (12 before the turn's
  // first window, after 14 steps of cf).
  const int stack = primed.nets[static_cast<int>(Behavior::kCorridorFollow)][0]->config().stack;
  WriteWithConfig(DefaultModelsDir() + "/tl.gnw", tmp.path() / "tl.gnw", "burn_in", 12);
  ASSERT_GT(12, stack);
  const BehaviorNets longer = BehaviorNets::Load(tmp.path().string());
  const TurnRun l = RunLongTurn(longer, 33, 14);
  ExpectMeanOfWindowedMembers(l);
  EXPECT_EQ(l.encodes, 12 + 33);
  const TurnRun p3 = RunLongTurn(primed, 33, 14);
  for (int k : {0, 10, 20, 30}) {  // primed with more frames than the 3-frame burn-in
    EXPECT_GT(std::abs(l.got[k].w - p3.got[k].w) + std::abs(l.got[k].v - p3.got[k].v), 1e-4)
        << "step " << k;
  }
  const int seq_len = primed.nets[static_cast<int>(Behavior::kTurnLeft)][0]->config().seq_len;
  WriteWithConfig(DefaultModelsDir() + "/tl.gnw", tmp.path() / "tl.gnw", "burn_in", seq_len + 1);
  try {
    BehaviorNets::Load(tmp.path().string());
    FAIL() << "a burn-in longer than the training window was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("tl.gnw: burn_in " + std::to_string(seq_len + 1) +
                                         ": only an LSTM behaviour's, and at most " +
                                         std::to_string(seq_len) + " (its seq_len"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::copy_file(DefaultModelsDir() + "/tl.gnw", tmp.path() / "tl.gnw",
                             std::filesystem::copy_options::overwrite_existing);
  WriteWithConfig(DefaultModelsDir() + "/cf.gnw", tmp.path() / "cf.gnw", "burn_in", 2);
  try {
    BehaviorNets::Load(tmp.path().string());
    FAIL() << "a burn-in on cf was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cf.gnw: burn_in 2: only an LSTM behaviour's"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::copy_file(DefaultModelsDir() + "/cf.gnw", tmp.path() / "cf.gnw",
                             std::filesystem::copy_options::overwrite_existing);
  WriteWithConfig(DefaultModelsDir() + "/tl.gnw", tmp.path() / "tl.gnw", "burn_in", -1);
  try {
    BehaviorNets::Load(tmp.path().string());
    FAIL() << "a negative burn-in was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("tl.gnw: config: burn_in: -1 (0 or more frames)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace gnbench
