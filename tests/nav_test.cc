// The GTL agent with the committed compact behaviour networks: it follows the plan's behaviours
// exactly (ground-truth localisation), keeps the success the committed weights measured on the
// demo area's standard suite, and a models folder without networks is refused naming the file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "server/area/bundle.h"
#include "server/eval/expert.h"
#include "server/eval/relabel.h"
#include "server/eval/report.h"
#include "server/eval/suite.h"
#include "server/nav/agents.h"
#include "server/nav/graphnav_agent.h"
#include "server/nn/sequence_net.h"
#include "server/nav/gtl_agent.h"
#include "server/nav/particle_filter.h"
#include "server/nav/subgraph.h"
#include "tests/test_support.h"

namespace gnbench {
namespace {

// graphnav_pf's estimate equals the annotator's node on 45.4% of the demo suite's steps with the
// committed models/compact (34.4% with the tr before its burn-in, 37.6% with the fd before that,
// 37.0% with tl's epoch 17 before its weight averaging, 36.0% before the
// LSTM behaviours ran within their training windows;
// the two GLNs before: 36.9% and 43.7%; random GLN weights: 6.9%); a
// guard below the measurement.
constexpr double kDemoLocalisationFloor = 0.30;

struct DemoRun {
  RunSummary summary;
  std::vector<EpisodeRecord> records;
  std::string json;
};

DemoRun RunDemo(const std::string& agent) {
  RegisterNavAgents();
  const Area area = LoadArea(testing::DemoYaml());
  const std::vector<NavTask> tasks = AuthorsTasks(area, testing::DemoTasks());
  SuiteOptions o;
  o.workers = 2;
  o.seed = 0;
  DemoRun r;
  r.records = RunSuite(area, CompiledScene::Compile(area), tasks, agent, o);
  r.summary = Summarize(area, tasks, r.records);
  r.json = JsonReport(r.summary, tasks, r.records, 0, "authors");
  return r;
}

TEST(Gtl, DemoSuiteWithTheCommittedNetworks) {
  const RunSummary s = RunDemo("gtl").summary;
  ASSERT_EQ(s.episodes, 24);
  std::printf("gtl on demo: success %d/%d, plan completion %.3f\n", s.success.successes, s.success.attempts,
              *s.plan_completion());
  // Ground-truth localisation: the behaviour it runs is the plan's at every step.
  ASSERT_TRUE(s.has_prediction);
  for (int b = 0; b < kNumBehaviors; ++b) {
    EXPECT_EQ(s.prediction[b].successes, s.prediction[b].attempts) << "behaviour " << b;
  }
  // A regression guard for the committed weights, the C++ inference and the agent together, not
  // the target (every goal of the suite): models/compact measured 15 of 24 successes and
  // 70.3% plan completion here (docs/experiments.md, "Learned behaviours"; with tl's epoch 17: 14 and 69.9%;
  // with one LSTM state from a behaviour's start, not windows: 14 and 69.5%; before tl's extra
  // data: 15 and 70%;
  // the weights before the pursuit expert's labels: 9 and 62%, before room starts and mirroring:
  // 10 and 70%); untrained or mis-wired networks reach none (they drive into the first wall).
  EXPECT_GE(s.success.successes, 8);
  EXPECT_GE(*s.plan_completion(), 0.6);
}

// Every cell of the paper's Table I (per behaviour, per difficulty, totals) and Table III
// (behaviour prediction per behaviour) is in the JSON report: a rate with its count, or null
// (printed "-") when there were no attempts.
void ExpectEveryTableCell(const nlohmann::json& j, const std::string& agent) {
  for (const char* b : {"cf", "fd", "tl", "tr", "s"}) {
    EXPECT_TRUE(j["per_behavior"].contains(b)) << agent << " Table I " << b;
    EXPECT_TRUE(j["behavior_prediction"].contains(b)) << agent << " Table III " << b;
    EXPECT_TRUE(j["behavior_prediction"][b].contains("attempts")) << agent << " Table III " << b;
  }
  for (const char* d : {"I", "II", "III"}) EXPECT_TRUE(j["per_difficulty"].contains(d)) << agent << " difficulty " << d;
  EXPECT_TRUE(j["summary"].contains("success_rate")) << agent;
  EXPECT_TRUE(j["summary"].contains("plan_completion")) << agent;
}

// The four agents that localise themselves (or not) from depth alone, on the demo's standard
// suite: every Table I and III cell is reported, the runs are deterministic, and none of them
// asks the runner for privileged data.
TEST(LearnedAgents, RunTheDemoSuiteWithEveryTableCellAndDeterministically) {
  RegisterNavAgents();
  for (const char* agent : {"graphnav", "graphnav_pf", "phasenet", "behavrnn"}) {
    const AgentNeeds needs = MakeAgent(agent)->needs();
    EXPECT_TRUE(needs.depth && !needs.pose && !needs.node) << agent << " must use depth only";
    const DemoRun a = RunDemo(agent);
    ASSERT_EQ(a.summary.episodes, 24) << agent;
    ASSERT_TRUE(a.summary.has_prediction) << agent;
    std::printf("%s on demo: success %d/%d, plan completion %.3f, behaviour prediction cf %s fd %s tl %s tr %s s %s\n", agent,
                a.summary.success.successes, a.summary.success.attempts, *a.summary.plan_completion(),
                RateCell(a.summary.prediction[0]).c_str(), RateCell(a.summary.prediction[1]).c_str(),
                RateCell(a.summary.prediction[2]).c_str(), RateCell(a.summary.prediction[3]).c_str(),
                RateCell(a.summary.prediction[4]).c_str());
    ExpectEveryTableCell(nlohmann::json::parse(a.json), agent);
    EXPECT_EQ(RunDemo(agent).json, a.json) << agent << ": a second run with the same seed differs";
  }
}

// Relabelling data collection (DAgger) with gtl as the learner: when the learner drives every
// block the robot goes exactly where gtl alone takes it, and every frame's label is what the expert
// says in the state the robot is in (a fresh expert replayed over the recorded poses).
TEST(Relabel, GtlDrivingIsGtlAndEveryLabelIsTheExperts) {
  RegisterNavAgents();
  const Area area = LoadArea(testing::DemoYaml());
  const auto scene = CompiledScene::Compile(area);
  const std::vector<NavTask> tasks = AuthorsTasks(area, testing::DemoTasks());
  RunnerOptions ro;
  ro.keep_trace = true;
  EpisodeRunner runner(scene, area, ro);
  RelabelOptions all;
  all.learner_share = 1.0;
  int compared = 0, turned_back = 0;
  for (int t : {0, 5, 11}) {
    auto gtl = MakeAgent("gtl");
    RelabelAgent relabel(std::make_unique<ExpertAgent>(), MakeAgent("gtl"), all);
    const EpisodeRecord a = runner.Run(tasks[t], *gtl, 3), b = runner.Run(tasks[t], relabel, 3);
    ASSERT_EQ(a.trace.size(), b.trace.size()) << "task " << t;
    EXPECT_EQ(a.outcome, b.outcome) << "task " << t;
    ExpertAgent replay;
    NodeAnnotator annotator(area);
    const ResolvedTask rt = ResolveTask(area, tasks[t]);
    EpisodeContext ctx;
    ctx.area = &area;
    ctx.plan = &rt.plan;
    ctx.start_pose = tasks[t].start;
    ctx.start_node = rt.start_node;
    ctx.annotator = &annotator;
    replay.Reset(ctx);
    for (size_t i = 0; i < a.trace.size(); ++i) {
      ASSERT_EQ(a.trace[i].pose.x, b.trace[i].pose.x) << "task " << t << " step " << i;
      ASSERT_EQ(a.trace[i].v, b.trace[i].v) << "task " << t << " step " << i;
      ASSERT_EQ(a.trace[i].w, b.trace[i].w) << "task " << t << " step " << i;
      EXPECT_EQ(a.trace[i].agent_behavior, b.trace[i].agent_behavior);
      Observation o;
      o.pose = b.trace[i].pose;
      const Action e = replay.Act(o);
      ASSERT_EQ(e.v, b.trace[i].label_v) << "task " << t << " step " << i;
      ASSERT_EQ(e.w, b.trace[i].label_w) << "task " << t << " step " << i;
      ++compared;
      turned_back += e.v == 0.0 && std::abs(e.w - b.trace[i].w) > 0.5;
    }
    EXPECT_EQ(std::count(relabel.driven().begin(), relabel.driven().end(), false), 0);
  }
  std::printf("relabelled %d gtl-driven frames, %d of them labelled with a turn in place against gtl's command\n",
              compared, turned_back);
  EXPECT_GT(compared, 100);
}

// The committed GLN localises: over the demo suite, graphnav_pf's estimate is the annotator's
// node on a floor of the steps (an untrained GLN, whose crop soon drifts off the robot, is far
// below it), and what it records for Fig. 6 is a distribution over the crop's edges.
TEST(GraphNavPf, TheCommittedGlnLocalisesOnTheDemoSuite) {
  const Area area = LoadArea(testing::DemoYaml());
  const std::vector<NavTask> tasks = AuthorsTasks(area, testing::DemoTasks());
  const std::string models = DefaultModelsDir();
  GraphNavAgent agent(BehaviorNets::Load(models), LocalizerEnsemble::Load(models), kGraphNavParticles);
  agent.set_record(true);
  RunnerOptions ro;
  ro.keep_trace = true;
  EpisodeRunner runner(CompiledScene::Compile(area), area, ro);
  int steps = 0, right = 0, edge_steps = 0, edge_right = 0;
  std::vector<EpisodeRecord> records;
  for (const NavTask& t : tasks) {
    const EpisodeRecord rec = runner.Run(t, agent, static_cast<unsigned>(t.id));
    records.push_back(rec);
    ASSERT_EQ(agent.trace().size(), rec.trace.size()) << "task " << t.id;
    for (const LocalizationStep& ls : agent.trace()) {
      const size_t i = static_cast<size_t>(ls.step);
      const StepRecord& sr = rec.trace[i];
      if (sr.node < 0) continue;
      ++steps;
      right += ls.estimate == sr.node;
      EXPECT_EQ(sr.agent_node, ls.estimate);
      if (ls.edges.empty()) continue;
      // The GLN's most probable edge against the annotated one: this node to the next different
      // node the annotator gave.
      const size_t best = static_cast<size_t>(std::max_element(ls.probability.begin(), ls.probability.end()) -
                                              ls.probability.begin());
      EXPECT_EQ(sr.agent_edge, ls.edges[best]);
      size_t k = i + 1;
      while (k < rec.trace.size() && (rec.trace[k].node < 0 || rec.trace[k].node == sr.node)) ++k;
      if (k < rec.trace.size()) {
        const int truth = area.topo.FindEdge(sr.node, rec.trace[k].node);
        if (truth >= 0) {
          ++edge_steps;
          edge_right += ls.edges[best] == truth;
        }
      }
      double sum = 0;
      for (float p : ls.probability) {
        EXPECT_GE(p, 0.0f);
        sum += p;
      }
      EXPECT_NEAR(sum, 1.0, 1e-4);
      EXPECT_EQ(ls.probability.size(), ls.edges.size());
    }
  }
  std::printf("graphnav_pf on demo: estimate = annotator's node on %d of %d steps (%.1f%%), GLN edge = annotated edge on %d of %d\n",
              right, steps, 100.0 * right / steps, edge_right, edge_steps);
  EXPECT_GE(static_cast<double>(right) / steps, kDemoLocalisationFloor);
  // The report's localisation accuracy is the same count.
  const RunSummary s = Summarize(area, tasks, records);
  ASSERT_TRUE(s.has_localization);
  EXPECT_EQ(s.localization_node.successes, right);
  EXPECT_EQ(s.localization_node.attempts, steps);
  EXPECT_EQ(s.localization_edge.successes, edge_right);
  EXPECT_EQ(s.localization_edge.attempts, edge_steps);
  const nlohmann::json j = nlohmann::json::parse(JsonReport(s, tasks, records, 0, "authors"));
  EXPECT_EQ(j["localization"]["edge"]["attempts"], edge_steps);
  // gtl is told its node: it reports no estimate, and the report says so.
  EXPECT_TRUE(nlohmann::json::parse(RunDemo("gtl").json)["localization"].is_null());
}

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
      for (int u = 0; u < c.width; ++u) d.at(u, v) = 0.4f + 2.5f * (0.5f + 0.5f * std::sin(0.11f * u + 0.07f * v + 0.3f * k));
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
      for (int j = lead + start - member->config().burn_in; j < lead + start; ++j) fresh.Step(frames[std::max(j, 0)]);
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
    EXPECT_NEAR(r.got[k].v, std::clamp(static_cast<double>(want[0]), -0.5, 0.5), 1e-5) << "step " << k;
    EXPECT_NEAR(r.got[k].w, std::clamp(static_cast<double>(want[1]), -1.5, 1.5), 1e-5) << "step " << k;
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
  EXPECT_EQ(r.encodes, steps * static_cast<long>(nets.nets[static_cast<int>(Behavior::kTurnLeft)].size()));
  int differs = 0;
  for (int k = 20; k < steps; ++k) {
    if (std::abs(r.one_state[k][1] - r.windowed[0][k][1]) > 1e-3) ++differs;
  }
  EXPECT_GT(differs, 0) << "one state from the turn's start gave the same commands: the test cannot tell the two apart";
}

// A behaviour with a second member (tl.2.gnw: a tl of the same input with other weights) runs
// both, each in its windows, and commands their mean, which is neither member's alone.
TEST(BehaviorExecutor, AnEnsembleCommandsTheMeanOfItsMembers) {
  testing::TempDir tmp;
  for (const auto& e : std::filesystem::directory_iterator(DefaultModelsDir())) {
    if (e.path().extension() == ".gnw") std::filesystem::copy_file(e.path(), tmp.path() / e.path().filename());
  }
  const int k = static_cast<int>(BehaviorNets::Load(tmp.path().string()).nets[static_cast<int>(Behavior::kTurnLeft)].size());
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
  std::filesystem::copy_file(tmp.path() / "tl.gnw", tmp.path() / ("tl." + std::to_string(k + 3) + ".gnw"));
  try {
    BehaviorNets::Load(tmp.path().string());
    FAIL() << "a member past a missing one was accepted";
  } catch (const std::runtime_error& e) {
    const std::string want = "tl." + std::to_string(k + 3) + ".gnw: ensemble member " + std::to_string(k + 3) +
                             " without member " + std::to_string(k + 2);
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
    EXPECT_NE(std::string(e.what()).find("tl." + std::to_string(k + 2) + ".gnw: an ensemble member must take the input of"),
              std::string::npos)
        << e.what();
  }
}

// A copy of the weight file `src` at `dst` with its header's config.KEY set to `value`.
void WriteWithConfig(const std::filesystem::path& src, const std::filesystem::path& dst, const std::string& key, int value) {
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
    if (e.path().extension() == ".gnw" && f.rfind("tl.", 0) != 0) std::filesystem::copy_file(e.path(), tmp.path() / f);
  }
  WriteWithConfig(DefaultModelsDir() + "/tl.gnw", tmp.path() / "tl.gnw", "burn_in", 0);  // the committed tl has one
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
    EXPECT_GT(std::abs(r.got[k].w - u.got[k].w) + std::abs(r.got[k].v - u.got[k].v), 1e-4) << "step " << k;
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
    EXPECT_GT(std::abs(l.got[k].w - p3.got[k].w) + std::abs(l.got[k].v - p3.got[k].v), 1e-4) << "step " << k;
  }
  const int seq_len = primed.nets[static_cast<int>(Behavior::kTurnLeft)][0]->config().seq_len;
  WriteWithConfig(DefaultModelsDir() + "/tl.gnw", tmp.path() / "tl.gnw", "burn_in", seq_len + 1);
  try {
    BehaviorNets::Load(tmp.path().string());
    FAIL() << "a burn-in longer than the training window was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("tl.gnw: burn_in " + std::to_string(seq_len + 1) + ": only an LSTM behaviour's, and at most " +
                                         std::to_string(seq_len) + " (its seq_len"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::copy_file(DefaultModelsDir() + "/tl.gnw", tmp.path() / "tl.gnw", std::filesystem::copy_options::overwrite_existing);
  WriteWithConfig(DefaultModelsDir() + "/cf.gnw", tmp.path() / "cf.gnw", "burn_in", 2);
  try {
    BehaviorNets::Load(tmp.path().string());
    FAIL() << "a burn-in on cf was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cf.gnw: burn_in 2: only an LSTM behaviour's"), std::string::npos) << e.what();
  }
  std::filesystem::copy_file(DefaultModelsDir() + "/cf.gnw", tmp.path() / "cf.gnw", std::filesystem::copy_options::overwrite_existing);
  WriteWithConfig(DefaultModelsDir() + "/tl.gnw", tmp.path() / "tl.gnw", "burn_in", -1);
  try {
    BehaviorNets::Load(tmp.path().string());
    FAIL() << "a negative burn-in was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("tl.gnw: config: burn_in: -1 (0 or more frames)"), std::string::npos) << e.what();
  }
}

// A GLN of another profile (paper, 320x240x20) beside the compact behaviour networks, or a
// behaviour network where a baseline is expected, is refused with both sizes / the kind named.
TEST(LearnedAgents, MismatchedNetworksAreRefusedNamingWhy) {
  const BehaviorNets nets = BehaviorNets::Load(DefaultModelsDir());
  const auto paper = testing::BinaryDir() / "nn_fixtures" / "gln_paper" / "gln.gnw";
  try {
    const std::shared_ptr<const GraphLocalizer> gln = GraphLocalizer::Load(paper.string());
    GraphNavAgent agent(nets, std::make_shared<const LocalizerEnsemble>(std::vector{gln}), kGraphNavParticles);
    FAIL() << "a paper-profile GLN was accepted beside compact behaviour networks";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gln: takes 320x240x20 stacks, the behaviour networks 80x60x8"), std::string::npos)
        << e.what();
  }
  try {
    SequenceNet::Load(DefaultModelsDir() + "/tl.gnw");
    FAIL() << "a behaviour network loaded as a baseline";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("tl.gnw: kind: 'lstm' is not a baseline network"), std::string::npos) << e.what();
  }
}

TEST(Gtl, AModelsFolderWithoutNetworksIsRefusedNamingTheFile) {
  testing::TempDir tmp;
  try {
    BehaviorNets::Load(tmp.path().string());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(tmp.path().string() + "/cf.gnw: cannot read"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gnbench

namespace gnbench {
namespace {

// Independent of CropSubgraph's BFS: hop counts by repeated relaxation over all edges.
std::vector<int> Hops(const TopoMap& t, int centre, bool forward) {
  std::vector<int> d(t.nodes.size(), 1 << 20);
  d[centre] = 0;
  for (size_t round = 0; round < t.nodes.size(); ++round) {
    bool changed = false;
    for (const auto& e : t.edges) {
      const int from = forward ? e.source : e.target, to = forward ? e.target : e.source;
      if (d[from] + 1 < d[to]) {
        d[to] = d[from] + 1;
        changed = true;
      }
    }
    if (!changed) break;
  }
  return d;
}

void CheckCrops(const Area& area, int every) {
  for (size_t c = 0; c < area.topo.nodes.size(); c += every) {
    const Subgraph s = CropSubgraph(area.topo, static_cast<int>(c));
    const auto fwd = Hops(area.topo, static_cast<int>(c), true), bwd = Hops(area.topo, static_cast<int>(c), false);
    std::vector<int> expected;
    for (size_t n = 0; n < area.topo.nodes.size(); ++n) {
      if (fwd[n] <= 3 || bwd[n] <= 2) expected.push_back(static_cast<int>(n));
    }
    EXPECT_EQ(s.nodes, expected) << area.name << " centre " << area.topo.nodes[c].name;
    for (size_t e = 0; e < area.topo.edges.size(); ++e) {
      const bool both = s.HasNode(area.topo.edges[e].source) && s.HasNode(area.topo.edges[e].target);
      EXPECT_EQ(s.HasEdge(static_cast<int>(e)), both);
    }
  }
}

TEST(Subgraph, ThreeAheadTwoBehindMatchesAnIndependentSearch) {
  CheckCrops(LoadArea(testing::DemoYaml()), 1);
  if (testing::HaveSharedMaps()) {
    const Area a3 = LoadArea(testing::SharedYaml("area_3"));
    CheckCrops(a3, 7);
    // A crop is a neighbourhood, not the map.
    const Subgraph s = CropSubgraph(a3.topo, 0);
    EXPECT_LT(s.nodes.size(), a3.topo.nodes.size() / 2);
  }
}

TEST(ParticleFilter, APerfectMeasurementConcentratesOnTheTrueNode) {
  const Area area = LoadArea(testing::DemoYaml());
  const TopoMap& t = area.topo;
  const int start = t.FindNode("hallway_1-5r");
  ASSERT_GE(start, 0);
  const int truth = t.edges[t.out_edges[start].front()].target;
  ParticleFilter pf(t, 500, 1);
  pf.Reset(start);
  pf.Predict();
  std::vector<double> edge_p(t.edges.size(), 0.0);
  for (int e : t.out_edges[truth]) edge_p[e] = 1.0 / t.out_edges[truth].size();
  pf.Update(ParticleFilter::NodeLikelihood(t, edge_p));
  EXPECT_EQ(pf.Estimate(), truth);
  EXPECT_DOUBLE_EQ(pf.Histogram()[truth], 1.0);
}

TEST(ParticleFilter, AUniformMeasurementSpreadsAsTheMotionModelSays) {
  const Area area = LoadArea(testing::DemoYaml());
  const TopoMap& t = area.topo;
  const int start = t.FindNode("hallway_1-5r");
  const int n = 200000;
  ParticleFilter pf(t, n, 7);
  pf.Reset(start);
  pf.Predict();
  pf.Update(std::vector<double>(t.nodes.size(), 1.0));
  const std::vector<double> h = pf.Histogram();
  // Closed form after one step: 0.8 at the start, 0.2 / k on each of its k successors.
  const double k = static_cast<double>(t.out_edges[start].size());
  ASSERT_GE(k, 2);
  auto tol = [&](double p) { return 5 * std::sqrt(p * (1 - p) / n) * 2; };  // resampling doubles the variance at most
  EXPECT_NEAR(h[start], 0.8, tol(0.8));
  std::vector<int> reachable = {start};
  for (int e : t.out_edges[start]) {
    EXPECT_NEAR(h[t.edges[e].target], 0.2 / k, tol(0.2 / k)) << t.nodes[t.edges[e].target].name;
    reachable.push_back(t.edges[e].target);
  }
  for (int p : pf.particles()) {
    EXPECT_NE(std::find(reachable.begin(), reachable.end(), p), reachable.end()) << "a particle moved two edges";
  }
  // Seeded: the same seed, the same particles.
  ParticleFilter again(t, n, 7);
  again.Reset(start);
  again.Predict();
  again.Update(std::vector<double>(t.nodes.size(), 1.0));
  EXPECT_EQ(again.particles(), pf.particles());
}

// With the neighbour motion model a moving particle goes to either end of an edge its node is on
// (the map's edges read both ways): after one step 0.8 at the start and 0.2 / k on each of its k
// neighbours, predecessors included, each counted once.
TEST(ParticleFilter, TheNeighbourMotionModelMovesAlongEdgesBothWays) {
  const Area area = LoadArea(testing::DemoYaml());
  const TopoMap& t = area.topo;
  const int start = t.FindNode("hallway_1-5r");
  std::vector<int> want;  // an independent list: successors in edge order, then predecessors
  for (int e : t.out_edges[start]) want.push_back(t.edges[e].target);
  for (int e : t.in_edges[start]) {
    const int s = t.edges[e].source;
    if (s != start && std::find(want.begin(), want.end(), s) == want.end()) want.push_back(s);
  }
  ASSERT_GT(want.size(), t.out_edges[start].size());  // the start has a predecessor that is no successor
  const int n = 200000;
  ParticleFilter pf(t, n, 7, 0.8, ParticleFilter::Motion::kNeighbours);
  EXPECT_EQ(pf.moves(start), want);
  ParticleFilter successors(t, 1, 7);
  EXPECT_EQ(successors.moves(start).size(), t.out_edges[start].size());
  pf.Reset(start);
  pf.Predict();
  pf.Update(std::vector<double>(t.nodes.size(), 1.0));
  const std::vector<double> h = pf.Histogram();
  const double k = static_cast<double>(want.size());
  auto tol = [&](double p) { return 5 * std::sqrt(p * (1 - p) / n) * 2; };
  EXPECT_NEAR(h[start], 0.8, tol(0.8));
  for (int m : want) EXPECT_NEAR(h[m], 0.2 / k, tol(0.2 / k)) << t.nodes[m].name;
  double listed = h[start];
  for (int m : want) listed += h[m];
  EXPECT_NEAR(listed, 1.0, 1e-9) << "a particle moved off the start's edges";
}

TEST(BehaviorSelector, OffPlanEstimatesKeepTheLastValidBehaviour) {
  const Area area = LoadArea(testing::DemoYaml());
  const TopoMap& t = area.topo;
  const auto plan = PlanPath(t, t.FindNode("office_1"), t.FindNode("WC_1"));
  ASSERT_TRUE(plan.has_value());
  ASSERT_GE(plan->nodes.size(), 4u);
  BehaviorSelector sel(t, plan->nodes, plan->behaviors);
  int off = -1;
  for (size_t n = 0; n < t.nodes.size() && off < 0; ++n) {
    if (std::find(plan->nodes.begin(), plan->nodes.end(), static_cast<int>(n)) == plan->nodes.end()) off = static_cast<int>(n);
  }
  EXPECT_EQ(sel.Select(plan->nodes[0]), static_cast<int>(plan->behaviors[0]));
  EXPECT_EQ(sel.Select(off), static_cast<int>(plan->behaviors[0]));  // off the plan: unchanged
  EXPECT_EQ(sel.Select(plan->nodes[2]), static_cast<int>(plan->behaviors[2]));
  EXPECT_EQ(sel.Select(off), static_cast<int>(plan->behaviors[2]));
  EXPECT_EQ(sel.Select(-1), static_cast<int>(plan->behaviors[2]));  // no estimate at all
  EXPECT_EQ(sel.last_valid_index(), 2);
  EXPECT_EQ(sel.Select(plan->nodes.back()), -1);  // the goal: nothing left to run
}

}  // namespace
}  // namespace gnbench
