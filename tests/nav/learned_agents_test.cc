// The learned agents with the committed compact networks on the demo suite. GTL follows the plan's
// behaviours exactly (ground-truth localisation), keeps the success the committed weights measured
// on the demo area's standard suite, and a models folder without networks is refused naming the
// file.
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

// graphnav_pf's estimate equals the annotator's node on 34.9% of the demo suite's steps with the
// committed models/compact, whose GLN also learns from 100 procedural floors (45.4% with the GLN
// of the areas alone; 34.4% with the tr before its burn-in, 37.6% with the fd before that,
// 37.0% with tl's epoch 17 before its weight averaging, 36.0% before the
// LSTM behaviours ran within their training windows;
// the two GLNs before: 36.9% and 43.7%; random GLN weights: 6.9%); a
// guard below the measurement.
constexpr double kDemoLocalisationFloor = 0.30;

// The built-in agents with the committed networks (or $GNBENCH_MODELS).
const AgentRegistry& Registry() {
  static const AgentRegistry registry = BuiltinAgents(DefaultModelsDir());
  return registry;
}

struct DemoRun {
  RunSummary summary;
  std::vector<EpisodeRecord> records;
  std::string json;
};

DemoRun RunDemo(const std::string& agent) {
  const Area area = LoadArea(testing::DemoYaml());
  const std::vector<NavTask> tasks = AuthorsTasks(area, testing::DemoTasks());
  SuiteOptions o;
  o.workers = 2;
  o.seed = 0;
  DemoRun r;
  r.records = RunSuite(
      {&area, CompiledScene::Compile(area)}, tasks, [&] { return Registry().Make(agent); }, o);
  r.summary = Summarize(area, tasks, r.records);
  r.json = JsonReport(r.summary, tasks, r.records, 0, "authors");
  return r;
}

TEST(Gtl, DemoSuiteWithTheCommittedNetworks) {
  const RunSummary s = RunDemo("gtl").summary;
  ASSERT_EQ(s.episodes, 24);
  std::printf("gtl on demo: success %d/%d, plan completion %.3f\n", s.success.successes,
              s.success.attempts, *s.plan_completion());
  // Ground-truth localisation: the behaviour it runs is the plan's at every step.
  ASSERT_TRUE(s.has_prediction);
  for (int b = 0; b < kNumBehaviors; ++b) {
    EXPECT_EQ(s.prediction[b].successes, s.prediction[b].attempts) << "behaviour " << b;
  }
  // A regression guard for the committed weights, the C++ inference and the agent together, not
  // the target (every goal of the suite): models/compact measured 15 of 24 successes and
  // 70.3% plan completion here (results/experiments/2026-12-17-learned-behaviours.md; with tl's
  // epoch 17: 14 and 69.9%; with one LSTM state from a behaviour's start, not windows: 14
  // and 69.5%; before tl's extra data: 15 and 70%; the weights before the pursuit expert's labels:
  // 9 and 62%, before room starts and mirroring: 10 and 70%); untrained or mis-wired networks reach
  // none (they drive into the first wall).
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
  for (const char* d : {"I", "II", "III"})
    EXPECT_TRUE(j["per_difficulty"].contains(d)) << agent << " difficulty " << d;
  EXPECT_TRUE(j["summary"].contains("success_rate")) << agent;
  EXPECT_TRUE(j["summary"].contains("plan_completion")) << agent;
}

// The four agents that localise themselves (or not) from depth alone, on the demo's standard
// suite: every Table I and III cell is reported, the runs are deterministic, and none of them
// asks the runner for privileged data.
TEST(LearnedAgents, RunTheDemoSuiteWithEveryTableCellAndDeterministically) {
  for (const char* agent : {"graphnav", "graphnav_pf", "phasenet", "behavrnn"}) {
    const AgentNeeds needs = Registry().Make(agent)->needs();
    EXPECT_TRUE(needs.depth && !needs.pose && !needs.node) << agent << " must use depth only";
    const DemoRun a = RunDemo(agent);
    ASSERT_EQ(a.summary.episodes, 24) << agent;
    ASSERT_TRUE(a.summary.has_prediction) << agent;
    std::printf(
        "%s on demo: success %d/%d, plan completion %.3f, behaviour prediction cf %s fd %s tl %s "
        "tr %s s %s\n",
        agent, a.summary.success.successes, a.summary.success.attempts,
        *a.summary.plan_completion(), RateCell(a.summary.prediction[0]).c_str(),
        RateCell(a.summary.prediction[1]).c_str(), RateCell(a.summary.prediction[2]).c_str(),
        RateCell(a.summary.prediction[3]).c_str(), RateCell(a.summary.prediction[4]).c_str());
    ExpectEveryTableCell(nlohmann::json::parse(a.json), agent);
    EXPECT_EQ(RunDemo(agent).json, a.json) << agent << ": a second run with the same seed differs";
  }
}

// The committed GLN localises: over the demo suite, graphnav_pf's estimate is the annotator's
// node on a floor of the steps (an untrained GLN, whose crop soon drifts off the robot, is far
// below it), and what it records for Fig. 6 is a distribution over the crop's edges.
TEST(GraphNavPf, TheCommittedGlnLocalisesOnTheDemoSuite) {
  const Area area = LoadArea(testing::DemoYaml());
  const std::vector<NavTask> tasks = AuthorsTasks(area, testing::DemoTasks());
  const std::string models = DefaultModelsDir();
  GraphNavAgent agent(BehaviorNets::Load(models), LocalizerEnsemble::Load(models),
                      kGraphNavParticles);
  agent.set_record(true);
  EpisodeOptions ro;
  ro.keep_trace = true;
  testing::Runner runner(CompiledScene::Compile(area), area, ro);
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
      const size_t best = static_cast<size_t>(
          std::max_element(ls.probability.begin(), ls.probability.end()) - ls.probability.begin());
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
  std::printf(
      "graphnav_pf on demo: estimate = annotator's node on %d of %d steps (%.1f%%), GLN edge = "
      "annotated edge on %d of %d\n",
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

// A GLN of another profile (paper, 320x240x20) beside the compact behaviour networks, or a
// behaviour network where a baseline is expected, is refused with both sizes / the kind named.
TEST(LearnedAgents, MismatchedNetworksAreRefusedNamingWhy) {
  const BehaviorNets nets = BehaviorNets::Load(DefaultModelsDir());
  const auto paper = testing::BinaryDir() / "nn_fixtures" / "gln_paper" / "gln.gnw";
  try {
    const std::shared_ptr<const GraphLocalizer> gln = GraphLocalizer::Load(paper.string());
    GraphNavAgent agent(nets, std::make_shared<const LocalizerEnsemble>(std::vector{gln}),
                        kGraphNavParticles);
    FAIL() << "a paper-profile GLN was accepted beside compact behaviour networks";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(
        std::string(e.what()).find("gln: takes 320x240x20 stacks, the behaviour networks 80x60x8"),
        std::string::npos)
        << e.what();
  }
  try {
    SequenceNet::Load(DefaultModelsDir() + "/tl.gnw");
    FAIL() << "a behaviour network loaded as a baseline";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("tl.gnw: kind: 'lstm' is not a baseline network"),
              std::string::npos)
        << e.what();
  }
}

TEST(Gtl, AModelsFolderWithoutNetworksIsRefusedNamingTheFile) {
  testing::TempDir tmp;
  try {
    BehaviorNets::Load(tmp.path().string());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(tmp.path().string() + "/cf.gnw: cannot read"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace gnbench
