// The evaluation suite: tasks, the annotator, episode semantics, metrics and reports, the expert.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "server/area/bundle.h"
#include "server/eval/annotator.h"
#include "server/eval/behavior_annotator.h"
#include "server/eval/noise.h"
#include "server/eval/relabel.h"
#include "server/eval/episode.h"
#include "server/eval/expert.h"
#include "server/eval/report.h"
#include "server/eval/suite.h"
#include "server/eval/task.h"
#include "tests/test_support.h"

namespace gnbench {
namespace {

// A scripted agent for the semantics tests: a fixed command, and nothing privileged.
class ConstantAgent : public Agent {
 public:
  ConstantAgent(double v, double w) : v_(v), w_(w) {}
  std::string name() const override { return "constant"; }
  AgentNeeds needs() const override { return {}; }
  void Reset(const EpisodeContext&) override {}
  Action Act(const Observation& o) override {
    EXPECT_EQ(o.depth, nullptr);  // it asked for nothing and gets nothing
    EXPECT_FALSE(o.pose.has_value());
    EXPECT_EQ(o.node, -1);
    Action a;
    a.v = v_;
    a.w = w_;
    return a;
  }

 private:
  double v_, w_;
};

class DemoEval : public ::testing::Test {
 protected:
  void SetUp() override {
    area_ = LoadArea(testing::DemoYaml());
    scene_ = CompiledScene::Compile(area_);
  }
  int N(const char* name) const { return area_.topo.FindNode(name); }
  std::string Name(int n) const { return n >= 0 ? area_.topo.nodes[n].name : std::string("none"); }
  NavTask Task(std::vector<std::string> plan, Pose2 start) const {
    NavTask t;
    t.area = area_.name;
    t.start = start;
    t.start_node = plan.front();
    t.goal_node = plan.back();
    t.plan = plan;
    return t;
  }
  Area area_;
  std::shared_ptr<const CompiledScene> scene_;
};

TEST_F(DemoEval, AnnotatorPlacesHandPlacedPoses) {
  NodeAnnotator a(area_);
  // In hallway_1 facing east, then west: the eastbound and westbound nodes.
  EXPECT_EQ(Name(a.Annotate({7.0, 6.9, 0.0})), "hallway_1-3r");
  EXPECT_EQ(Name(a.Annotate({7.0, 7.1, M_PI})), "hallway_1-3l");
  // Inside office_2 facing away from its door: no node there matches south, so the room's node.
  EXPECT_EQ(Name(a.Annotate({8.5, 3.0, -M_PI / 2})), "office_2");
  // At the door, facing out of the room.
  EXPECT_EQ(Name(a.Annotate({8.5, 5.5, M_PI / 2})), "office_2_door");
  // Inside a room, a corridor node never wins even when nearer and heading-compatible.
  EXPECT_EQ(Name(a.Annotate({8.5, 5.7, 0.0})), "office_2");
  // Outside every room of the semantic map: no node.
  EXPECT_EQ(a.Annotate({0.3, 0.3, 0.0}), NodeAnnotator::kNone);
  // The dataset rule: office_1 cannot be followed by a far corridor node.
  EXPECT_EQ(a.AnnotateWithNeighbourRule({7.0, 6.9, 0.0}, N("office_1")), NodeAnnotator::kUnlabelled);
  EXPECT_EQ(Name(a.AnnotateWithNeighbourRule({7.0, 6.9, 0.0}, N("hallway_1-2r"))), "hallway_1-3r");
}

TEST(Annotator, HandPlacedPosesOnArea3) {
  GNBENCH_REQUIRE_SHARED_MAPS();
  const Area area = LoadArea(testing::SharedYaml("area_3"));
  NodeAnnotator a(area);
  const TopoMap& t = area.topo;
  int checked = 0;
  for (const Node& n : t.nodes) {
    // A corridor node, standing on it and facing along its corridor (its cf edge): itself.
    if (n.kind == NodeKind::kCorridor) {
      for (int e : t.out_edges[n.index]) {
        if (t.edges[e].behavior != Behavior::kCorridorFollow) continue;
        EXPECT_EQ(a.Annotate({n.world.x(), n.world.y(), t.edges[e].heading}), n.index) << n.name;
        ++checked;
        break;
      }
    }
    // A door node, facing out along its exits' mean heading: itself or its room's node.
    if (n.kind == NodeKind::kDoor && area.RoomAt(n.world) && area.RoomAt(n.world)->enclosed) {
      const int fd = t.in_edges[n.index].empty() ? -1 : t.in_edges[n.index][0];
      if (fd >= 0) {
        EXPECT_EQ(a.Annotate({n.world.x(), n.world.y(), t.edges[fd].heading}), n.index) << n.name;
        ++checked;
      }
    }
  }
  // Inside office_1 facing away from its door: office_1.
  const Node& office = t.nodes[t.FindNode("office_1")];
  const Node& door = t.nodes[t.FindNode("office_1_door")];
  const Eigen::Vector2d away = office.world - door.world;
  EXPECT_EQ(a.Annotate({office.world.x(), office.world.y(), std::atan2(away.y(), away.x())}), office.index);
  EXPECT_GT(checked, 40);
}

TEST_F(DemoEval, EdgesOfANodeSequence) {
  const int a = N("office_1"), b = N("office_1_door"), c = N("hallway_1-2r");
  const std::vector<int> edges = EdgesOfNodeSequence(area_.topo, {a, a, -2, b, b, -1, c});
  EXPECT_EQ(edges[0], area_.topo.FindEdge(a, b));
  EXPECT_EQ(edges[1], area_.topo.FindEdge(a, b));
  EXPECT_EQ(edges[2], -1);
  EXPECT_EQ(edges[3], area_.topo.FindEdge(b, c));
  EXPECT_EQ(edges[6], -1);  // no next node
}

TEST_F(DemoEval, ReachingTheGoalIsSuccess) {
  EpisodeRunner runner(scene_, area_);
  ConstantAgent north(0.5, 0.0);
  const EpisodeRecord r = runner.Run(Task({"office_1", "office_1_door"}, {3.5, 3.8, M_PI / 2}), north, 1);
  EXPECT_EQ(r.outcome, Outcome::kSuccess) << r.reason;
  EXPECT_DOUBLE_EQ(r.plan_completion, 1.0);
  ASSERT_EQ(r.edges.size(), 1u);
  EXPECT_TRUE(r.edges[0].attempted && r.edges[0].succeeded);
}

TEST_F(DemoEval, AnOffPlanNodeIsDeviation) {
  EpisodeRunner runner(scene_, area_);
  ConstantAgent north(0.5, 0.0);
  // Straight north out of office_1, across hallway_1: the plan wanted a right turn.
  const EpisodeRecord r =
      runner.Run(Task({"office_1", "office_1_door", "hallway_1-2r", "hallway_1-3r"}, {3.5, 3.8, M_PI / 2}), north, 1);
  EXPECT_EQ(r.outcome, Outcome::kDeviation);
  EXPECT_EQ(r.reason.rfind("deviated at node ", 0), 0u) << r.reason;
  EXPECT_NEAR(r.plan_completion, 2.0 / 4.0, 1e-12);
  EXPECT_TRUE(r.edges[0].succeeded);
  EXPECT_TRUE(r.edges[1].attempted);
  EXPECT_FALSE(r.edges[1].succeeded);
  EXPECT_FALSE(r.edges[2].attempted);
}

TEST_F(DemoEval, CollisionStuckAndStepLimitEndEpisodes) {
  EpisodeRunner runner(scene_, area_);
  ConstantAgent west(0.5, 0.0);
  EpisodeRecord r = runner.Run(Task({"office_1", "office_1_door"}, {3.5, 3.8, M_PI}), west, 1);
  EXPECT_EQ(r.outcome, Outcome::kCollision);
  EXPECT_EQ(r.reason, "collision with wall");
  ConstantAgent still(0.0, 0.0);
  r = runner.Run(Task({"office_1", "office_1_door"}, {3.5, 3.8, 0}), still, 1);
  EXPECT_EQ(r.outcome, Outcome::kStuck);
  EXPECT_EQ(r.steps, 50);
  RunnerOptions o;
  o.max_steps = 30;
  EpisodeRunner short_runner(scene_, area_, o);
  ConstantAgent spin(0.0, 1.0);  // spinning in place passes the door node's heading, not the goal
  r = short_runner.Run(Task({"office_1", "office_1_door", "hallway_1-2r", "hallway_1-3r"}, {3.5, 3.8, 0}), spin, 1);
  EXPECT_EQ(r.outcome, Outcome::kStepLimit);
  EXPECT_EQ(r.steps, 30);
  o.max_steps = -1;
  EXPECT_THROW(EpisodeRunner(scene_, area_, o), std::invalid_argument);
}

TEST_F(DemoEval, BadTasksAreReportedAndTheRestRun) {
  std::vector<NavTask> tasks = AuthorsTasks(area_, testing::DemoTasks());
  tasks.resize(4);
  tasks[1].start = {1.0, 7.0, 0};  // in the west wall
  tasks[2].plan = {"office_1", "office_99"};
  tasks[2].goal_node = "office_99";
  tasks[3].plan.clear();  // no plan
  for (size_t i = 0; i < tasks.size(); ++i) tasks[i].id = static_cast<int>(i);
  SuiteOptions opt;
  const auto records = RunSuite(area_, scene_, tasks, "expert", opt);
  EXPECT_EQ(records[0].outcome, Outcome::kSuccess) << records[0].reason;
  EXPECT_EQ(records[1].outcome, Outcome::kInvalid);
  EXPECT_NE(records[1].reason.find("collision with wall"), std::string::npos) << records[1].reason;
  EXPECT_EQ(records[2].outcome, Outcome::kInvalid);
  EXPECT_NE(records[2].reason.find("unknown node 'office_99'"), std::string::npos) << records[2].reason;
  EXPECT_EQ(records[3].outcome, Outcome::kNoPlan);
  const RunSummary s = Summarize(area_, tasks, records);
  EXPECT_EQ(s.episodes, 1);
  EXPECT_EQ(s.not_run, 3);
  EXPECT_THROW(RunSuite(area_, scene_, tasks, "nobody", opt), std::invalid_argument);
}

TEST_F(DemoEval, AnAuthorsTaskOffTheImageIsReportedAndTheRestRun) {
  testing::TempDir tmp;
  const std::string path = (tmp.path() / "demo_tasks.json").string();
  std::ofstream(path) << R"({"tasks": [
    {"start_room": "office_1", "end_room": "office_2", "start_px": [236, 70], "end_px": [236, 170], "start_orientation": 1.57},
    {"start_room": "office_1", "end_room": "office_2", "start_px": [-9, 70], "end_px": [236, 170], "start_orientation": 1.57}]})";
  const std::vector<NavTask> tasks = AuthorsTasks(area_, path);
  ASSERT_EQ(tasks.size(), 2u);
  EXPECT_NE(tasks[1].error.find("demo_tasks.json: tasks[1]: pixel (row -9, col 70) lies outside the image"), std::string::npos)
      << tasks[1].error;
  const auto records = RunSuite(area_, scene_, tasks, "expert", {});
  EXPECT_EQ(records[0].outcome, Outcome::kSuccess) << records[0].reason;
  EXPECT_EQ(records[1].outcome, Outcome::kInvalid);
  EXPECT_NE(records[1].reason.find("outside the image"), std::string::npos) << records[1].reason;
  // The error survives a round trip through the task list.
  EXPECT_EQ(TasksFromJson(TasksToJson(tasks), "x")[1].error, tasks[1].error);
}

TEST_F(DemoEval, MetricsOfSyntheticEpisodes) {
  // Three hand-made records: a success (I), a deviation after two of four edges (I), and a task
  // without a plan. Hand-computed Table I cells follow.
  std::vector<NavTask> tasks(3);
  std::vector<EpisodeRecord> recs(3);
  const TopoMap& t = area_.topo;
  auto edge = [&](const char* a, const char* b) { return t.FindEdge(N(a), N(b)); };
  recs[0].outcome = Outcome::kSuccess;
  recs[0].plan_completion = 1.0;
  recs[0].difficulty = Difficulty::kI;
  recs[0].edges = {{edge("office_1", "office_1_door"), Behavior::kFindDoor, true, true},
                   {edge("office_1_door", "hallway_1-2r"), Behavior::kTurnRight, true, true}};
  recs[0].trace = {{0, {}, 0, 0, -1, 0, 1, 1}, {1, {}, 0, 0, -1, 1, 0, 3}};  // fd right, tr wrong
  recs[1].outcome = Outcome::kDeviation;
  recs[1].plan_completion = 0.6;
  recs[1].difficulty = Difficulty::kI;
  recs[1].edges = {{edge("office_2", "office_2_door"), Behavior::kFindDoor, true, true},
                   {edge("office_2_door", "hallway_1-4r"), Behavior::kTurnRight, true, true},
                   {edge("hallway_1-4r", "hallway_1-5r"), Behavior::kCorridorFollow, true, false},
                   {edge("hallway_1-5r", "hallway_2-1u"), Behavior::kTurnLeft, false, false}};
  recs[2].outcome = Outcome::kNoPlan;
  for (auto& r : recs) r.agent = "synthetic";
  const RunSummary s = Summarize(area_, tasks, recs);
  EXPECT_EQ(s.episodes, 2);
  EXPECT_EQ(RateCell(s.per_behavior[static_cast<int>(Behavior::kFindDoor)]), "100.0 (2)");
  EXPECT_EQ(RateCell(s.per_behavior[static_cast<int>(Behavior::kTurnRight)]), "100.0 (2)");
  EXPECT_EQ(RateCell(s.per_behavior[static_cast<int>(Behavior::kCorridorFollow)]), "0.0 (1)");
  EXPECT_EQ(RateCell(s.per_behavior[static_cast<int>(Behavior::kTurnLeft)]), "- (0)");
  EXPECT_EQ(RateCell(s.per_behavior[static_cast<int>(Behavior::kStraight)]), "- (0)");
  EXPECT_NEAR(*s.success.value(), 0.5, 1e-12);
  EXPECT_NEAR(*s.plan_completion(), 0.8, 1e-12);
  EXPECT_NEAR(*s.per_difficulty[0].completion(), 0.8, 1e-12);
  EXPECT_FALSE(s.per_difficulty[1].success.value().has_value());
  EXPECT_EQ(RateCell(s.prediction[static_cast<int>(Behavior::kFindDoor)]), "100.0 (1)");
  EXPECT_EQ(RateCell(s.prediction[static_cast<int>(Behavior::kTurnRight)]), "0.0 (1)");
  EXPECT_EQ(RateCell(s.turns_out_of_rooms), "100.0 (2)");
  const std::string md = MarkdownReport(s, tasks, recs);
  EXPECT_NE(md.find("| demo | synthetic | 0.0 (1) | 100.0 (2) | 100.0 (2) | - (0) | - (0) | 50.0 / 80.0 | - / - | - / - | 50.0 / 80.0 |"),
            std::string::npos) << md;
  const auto j = nlohmann::json::parse(JsonReport(s, tasks, recs, 7, "synthetic"));
  EXPECT_DOUBLE_EQ(j["summary"]["success_rate"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["summary"]["plan_completion"].get<double>(), 0.8);
  EXPECT_TRUE(j["summary"]["protocol_ceiling"].is_null());
  EXPECT_EQ(j["summary"]["episodes"], 2);
  EXPECT_TRUE(j["per_behavior"]["tl"]["rate"].is_null());
}

TEST_F(DemoEval, ExpertSolvesTheStandardSuiteDeterministically) {
  const std::vector<NavTask> tasks = AuthorsTasks(area_, testing::DemoTasks());
  SuiteOptions one;
  one.seed = 3;
  const auto a = RunSuite(area_, scene_, tasks, "expert", one);
  SuiteOptions two = one;
  two.workers = 2;
  const auto b = RunSuite(area_, scene_, tasks, "expert", two);
  const RunSummary sa = Summarize(area_, tasks, a), sb = Summarize(area_, tasks, b);
  EXPECT_EQ(JsonReport(sa, tasks, a, 3, "authors"), JsonReport(sb, tasks, b, 3, "authors"));
  EXPECT_EQ(CsvReport(tasks, a), CsvReport(tasks, b));
  EXPECT_EQ(sa.ceiling.successes, 24);
  for (const EpisodeRecord& r : a) EXPECT_EQ(r.outcome, Outcome::kSuccess) << r.task_id << ": " << r.reason;
}

TEST(Expert, AuthorsTasksOfArea3MeetTheTarget) {
  GNBENCH_REQUIRE_SHARED_MAPS();
  const Area area = LoadArea(testing::SharedYaml("area_3"));
  const auto scene = CompiledScene::Compile(area);
  const std::vector<NavTask> tasks = AuthorsTasks(area, testing::SharedTasks("area_3"));
  SuiteOptions opt;
  opt.workers = 2;
  const auto records = RunSuite(area, scene, tasks, "expert", opt);
  const RunSummary s = Summarize(area, tasks, records);
  std::printf("area_3 expert: success %d/%d, ceiling %d/%d, success within ceiling %s\n", s.success.successes,
              s.episodes, s.ceiling.successes, s.ceiling.attempts, RateCell(s.success_within_ceiling).c_str());
  for (const EpisodeRecord& r : records) {
    if (r.outcome != Outcome::kSuccess) std::printf("  task %d: %s\n", r.task_id, r.reason.c_str());
  }
  ASSERT_GT(s.success_within_ceiling.attempts, 0);
  EXPECT_GE(*s.success_within_ceiling.value(), 0.98);
}

// The pursuit law (the default) against segment tracking on the same paths, the first 40 of
// area_3's authors' tasks: no fewer successes, and commands that change continuously (the behaviour networks'
// labels): in-place turns and the step-to-step change of (v, w) at most half of segment
// tracking's, which stops at every bend of the path. Most episodes are tracked by pursuit.
TEST(Expert, PursuitKeepsThePlanWithContinuousCommands) {
  GNBENCH_REQUIRE_SHARED_MAPS();
  const Area area = LoadArea(testing::SharedYaml("area_3"));
  const auto scene = CompiledScene::Compile(area);
  std::vector<NavTask> tasks = AuthorsTasks(area, testing::SharedTasks("area_3"));
  tasks.resize(40);
  EpisodeRunner runner(scene, area);
  struct Tally {
    int successes = 0, pursued = 0, steps = 0, in_place = 0;
    double change = 0;
  };
  auto run = [&](bool pursuit) {
    ExpertAgent expert({}, true, pursuit);
    Tally t;
    for (const NavTask& task : tasks) {
      const EpisodeRecord r = runner.Run(task, expert, 0);
      t.successes += r.outcome == Outcome::kSuccess;
      t.pursued += expert.pursuit();
      for (size_t i = 0; i < r.trace.size(); ++i) {
        ++t.steps;
        t.in_place += r.trace[i].v < 0.05 && std::abs(r.trace[i].w) > 0.3;
        if (i > 0) t.change += std::abs(r.trace[i].v - r.trace[i - 1].v) + std::abs(r.trace[i].w - r.trace[i - 1].w);
      }
    }
    std::printf("area_3 expert, %s: %d/%zu successes, %d pursued, %d steps, in place %.3f, mean change %.3f\n",
                pursuit ? "pursuit" : "segments", t.successes, tasks.size(), t.pursued, t.steps,
                static_cast<double>(t.in_place) / t.steps, t.change / t.steps);
    return t;
  };
  const Tally p = run(true), s = run(false);
  EXPECT_EQ(s.pursued, 0);
  EXPECT_GE(p.pursued, static_cast<int>(tasks.size() * 8 / 10));
  EXPECT_GE(p.successes, s.successes);
  EXPECT_LE(static_cast<double>(p.in_place) / p.steps, 0.5 * s.in_place / s.steps);
  EXPECT_LE(p.change / p.steps, 0.5 * s.change / s.steps);
}

TEST_F(DemoEval, RandomTasksAreSeededFilteredAndReplayable) {
  const auto a = RandomTasks(area_, 12, 5);
  const auto b = RandomTasks(area_, 12, 5);
  const auto c = RandomTasks(area_, 12, 6);
  EXPECT_EQ(TasksToJson(a), TasksToJson(b));
  EXPECT_NE(TasksToJson(a), TasksToJson(c));
  for (const NavTask& t : a) {
    const ResolvedTask r = ResolveTask(area_, t);
    ASSERT_TRUE(r.error.empty()) << r.error;
    EXPECT_EQ(area_.topo.nodes[r.start_node].kind, NodeKind::kRoom);
    EXPECT_EQ(area_.topo.nodes[r.goal_node].kind, NodeKind::kRoom);
    EXPECT_EQ(PlanPath(area_.topo, r.start_node, r.goal_node)->nodes.size(), t.plan.size());
    const double d = std::abs(std::remainder(t.start.yaw - area_.topo.edges[r.plan.edges[0]].heading, 2 * M_PI));
    EXPECT_LE(d, 20 * M_PI / 180 + 1e-9);
  }
  // Replay: the JSON reads back into the same tasks, bit for bit.
  const auto back = TasksFromJson(TasksToJson(a), "round trip");
  EXPECT_EQ(TasksToJson(back), TasksToJson(a));
  RandomTaskFilter f;
  f.difficulty = Difficulty::kII;
  EXPECT_THROW(RandomTasks(area_, 3, 1, f), std::invalid_argument);  // the demo has no 11-node plans
  f = {};
  f.min_plan_nodes = 7;
  for (const NavTask& t : RandomTasks(area_, 5, 1, f)) EXPECT_GE(t.plan.size(), 7u);
  EXPECT_THROW(TasksFromJson("{\"tasks\": [{\"start\": {\"x\": 1}}]}", "bad.json"), std::invalid_argument);
  try {
    TasksFromJson("{\"tasks\": [{\"start\": {\"x\": 1, \"y\": 2, \"yaw\": 0}, \"start_node\": 3}]}", "bad.json");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json: tasks[0].start_node"), std::string::npos) << e.what();
  }
}

TEST(Noise, FollowsThePapersRecurrence) {
  VelocityNoise noise(42);
  // The same draws, by hand: n ~ N(0, 0.2) then N(0, 1) from the same engine, z <- 0.95 z + 0.05 n.
  std::mt19937_64 rng(42);
  std::normal_distribution<double> np(0.0, 0.2), nt(0.0, 1.0);
  double zp = 0, zt = 0;
  double sum_sq = 0;
  for (int i = 0; i < 2000; ++i) {
    const double a = np(rng), b = nt(rng);
    zp = 0.95 * zp + 0.05 * a;
    zt = 0.95 * zt + 0.05 * b;
    const auto [p, t] = noise.Next();
    ASSERT_DOUBLE_EQ(p, zp) << i;
    ASSERT_DOUBLE_EQ(t, zt) << i;
    sum_sq += t * t;
  }
  // Stationary variance of the AR(1): 0.05^2 / (1 - 0.95^2) * sigma^2 = 0.0256 for sigma 1.
  EXPECT_NEAR(sum_sq / 2000, 0.0256, 0.012);
  VelocityNoise again(42);
  EXPECT_EQ(again.Next(), VelocityNoise(42).Next());
}

TEST_F(DemoEval, NoisyExpertKeepsTheExpertsCommandAsLabel) {
  EpisodeRunner runner(scene_, area_);
  NoisyAgent noisy(std::make_unique<ExpertAgent>());
  const std::vector<NavTask> tasks = AuthorsTasks(area_, testing::DemoTasks());
  const EpisodeRecord r = runner.Run(tasks[0], noisy, 9);
  ASSERT_GT(r.trace.size(), 10u);
  VelocityNoise z(0x9e3779b97f4a7c15ULL ^ 9u);
  for (const StepRecord& s : r.trace) {
    const auto [zp, zt] = z.Next();
    ASSERT_NEAR(s.v - s.label_v, zp, 1e-12);
    ASSERT_NEAR(s.w - s.label_w, zt, 1e-12);
  }
  EXPECT_EQ(noisy.name(), "expert+noise");
}

// The relabelling agent with a learner share of 0 is the noisy expert of plain data collection,
// step for step; a share outside [0, 1] is refused.
TEST_F(DemoEval, RelabelAgentWithoutTheLearnerIsTheNoisyExpert) {
  EpisodeRunner runner(scene_, area_);
  const std::vector<NavTask> tasks = AuthorsTasks(area_, testing::DemoTasks());
  NoisyAgent noisy(std::make_unique<ExpertAgent>());
  RelabelOptions none;
  none.learner_share = 0.0;
  RelabelAgent relabel(std::make_unique<ExpertAgent>(), std::make_unique<ExpertAgent>(), none);
  const EpisodeRecord a = runner.Run(tasks[1], noisy, 5), b = runner.Run(tasks[1], relabel, 5);
  ASSERT_GT(a.trace.size(), 10u);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (size_t i = 0; i < a.trace.size(); ++i) {
    ASSERT_EQ(a.trace[i].v, b.trace[i].v) << i;
    ASSERT_EQ(a.trace[i].w, b.trace[i].w) << i;
    ASSERT_EQ(a.trace[i].label_v, b.trace[i].label_v) << i;
    ASSERT_EQ(a.trace[i].label_w, b.trace[i].label_w) << i;
  }
  EXPECT_EQ(std::count(relabel.driven().begin(), relabel.driven().end(), true), 0);
  RelabelOptions bad;
  bad.learner_share = 1.5;
  EXPECT_THROW(RelabelAgent(std::make_unique<ExpertAgent>(), std::make_unique<ExpertAgent>(), bad),
               std::invalid_argument);
}

double BehaviorAgreement(const Area& area, const std::vector<EpisodeRecord>& records, int* frames) {
  int agree = 0, total = 0;
  int confusion[kNumBehaviors][kNumBehaviors] = {};
  for (const EpisodeRecord& r : records) {
    if (r.outcome != Outcome::kSuccess) continue;
    std::vector<Pose2> poses;
    for (const StepRecord& s : r.trace) poses.push_back(s.pose);
    const std::vector<int> labels = AnnotateBehaviors(area, poses);
    for (size_t i = 0; i < labels.size(); ++i) {
      if (labels[i] < 0 || r.trace[i].true_behavior < 0) continue;
      ++total;
      agree += labels[i] == r.trace[i].true_behavior;
      ++confusion[r.trace[i].true_behavior][labels[i]];
    }
  }
  std::printf("%s: plan behaviour (rows) vs heuristic label (columns), frames:\n      cf    fd    tl    tr     s\n",
              area.name.c_str());
  for (Behavior b : kAllBehaviors) {
    std::printf("%-3s", BehaviorName(b));
    for (Behavior c : kAllBehaviors) std::printf(" %5d", confusion[static_cast<int>(b)][static_cast<int>(c)]);
    std::printf("\n");
  }
  *frames = total;
  return total ? static_cast<double>(agree) / total : 0.0;
}

TEST_F(DemoEval, BehaviourHeuristicsAgreeWithThePlanOnExpertTrajectories) {
  const std::vector<NavTask> tasks = AuthorsTasks(area_, testing::DemoTasks());
  const auto records = RunSuite(area_, scene_, tasks, "expert", {});
  int frames = 0;
  const double agreement = BehaviorAgreement(area_, records, &frames);
  std::printf("demo: behaviour heuristics agree with the plan on %.1f%% of %d labelled frames\n", 100 * agreement, frames);
  EXPECT_GT(frames, 1000);
  // The heuristics label a 2 m disc around each room transition by its turn, while the plan
  // switches behaviour at nodes a metre or so from the doors: they disagree in those margins (the
  // confusion printed above is turn-versus-cf at the edges of turns, never tl versus tr), so
  // agreement is well short of 100%. Measured: 58% on the demo, 61% on area_3.
  EXPECT_GE(agreement, 0.5);
}

// Random starts placed in the room (the dataset's --starts room) sit where the authors put theirs:
// inside the start room, clear of obstacles, facing the first edge within 20 degrees, and as far
// from the door as the authors' starts are (median within a factor of two, per area); kNode
// starts are exactly the room node, as before kRoom existed.
TEST(RandomStarts, InTheRoomAsTheAuthorsPlaceThem) {
  GNBENCH_REQUIRE_SHARED_MAPS();
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  for (const char* name : {"area_1", "area_3", "area_5b", "area_6"}) {
    SCOPED_TRACE(name);
    const Area area = LoadArea(testing::SharedYaml(name));
    auto door_distance = [&](const NavTask& t) {
      const Eigen::Vector2d door = area.topo.nodes[area.topo.FindNode(t.plan[1])].world;
      return (door - Eigen::Vector2d(t.start.x, t.start.y)).norm();
    };
    std::vector<double> authors, ours;
    for (const NavTask& t : AuthorsTasks(area, testing::SharedTasks(name))) authors.push_back(door_distance(t));
    RandomTaskFilter f;
    f.start = StartPlacement::kRoom;
    const std::vector<NavTask> room = RandomTasks(area, 100, 7, f);
    const std::vector<NavTask> node = RandomTasks(area, 100, 7);
    for (size_t i = 0; i < room.size(); ++i) {
      const NavTask& t = room[i];
      const ResolvedTask r = ResolveTask(area, t);
      ASSERT_TRUE(r.error.empty()) << r.error;
      const Eigen::Vector2d p(t.start.x, t.start.y);
      const Room* in = area.RoomAt(p);
      ASSERT_NE(in, nullptr) << "task " << i << " starts outside every room";
      EXPECT_EQ(in->node, r.start_node) << "task " << i;
      EXPECT_GE(area.ClearanceAt(p), 0.30 - 1e-6) << "task " << i;
      const double d = std::abs(std::remainder(t.start.yaw - area.topo.edges[r.plan.edges[0]].heading, 2 * M_PI));
      EXPECT_LE(d, 20 * M_PI / 180 + 1e-9);
      ours.push_back(door_distance(t));
    }
    for (const NavTask& t : node) {
      const Eigen::Vector2d at = area.topo.nodes[area.topo.FindNode(t.start_node)].world;
      EXPECT_EQ(t.start.x, at.x());
      EXPECT_EQ(t.start.y, at.y());
    }
    std::printf("%s: median start-to-door distance %.2f m (authors' tasks) vs %.2f m (room starts)\n", name,
                median(authors), median(ours));
    EXPECT_GT(median(ours), median(authors) / 2);
    EXPECT_LT(median(ours), median(authors) * 2);
    EXPECT_EQ(TasksToJson(RandomTasks(area, 100, 7, f)), TasksToJson(room));  // seeded
  }
  EXPECT_EQ(StartPlacementFromName("room", "--starts"), StartPlacement::kRoom);
  try {
    StartPlacementFromName("door", "--starts");
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--starts: 'node' or 'room', got 'door'"), std::string::npos) << e.what();
  }
}

TEST(BehaviourHeuristics, ExpertTrajectoriesOfArea3) {
  GNBENCH_REQUIRE_SHARED_MAPS();
  const Area area = LoadArea(testing::SharedYaml("area_3"));
  const auto scene = CompiledScene::Compile(area);
  std::vector<NavTask> tasks = AuthorsTasks(area, testing::SharedTasks("area_3"));
  tasks.resize(30);
  const auto records = RunSuite(area, scene, tasks, "expert", {});
  int frames = 0;
  const double agreement = BehaviorAgreement(area, records, &frames);
  std::printf("area_3: behaviour heuristics agree with the plan on %.1f%% of %d labelled frames\n", 100 * agreement, frames);
  EXPECT_GE(agreement, 0.5);
}

TEST(BehaviourHeuristics, SyntheticTurnIntoARoom) {
  const Area area = LoadArea(testing::DemoYaml());
  // East along hallway_1 at y = 7, then a right turn south through office_2's door (x = 8.5).
  std::vector<Pose2> poses;
  for (double x = 5.0; x < 8.5; x += 0.1) poses.push_back({x, 7.0, 0.0});
  for (int k = 1; k <= 9; ++k) poses.push_back({8.5, 7.0, -k * M_PI / 18});
  for (double y = 6.9; y > 3.5; y -= 0.1) poses.push_back({8.5, y, -M_PI / 2});
  const std::vector<int> labels = AnnotateBehaviors(area, poses);
  EXPECT_EQ(labels.front(), static_cast<int>(Behavior::kCorridorFollow));
  EXPECT_EQ(labels.back(), -1);  // deep inside the room, far from the transition: nothing
  int tr = 0;
  for (int l : labels) tr += l == static_cast<int>(Behavior::kTurnRight);
  EXPECT_GT(tr, 20);
  // Out of the room: find door first, then a left turn out of the door towards the west.
  std::vector<Pose2> out;
  for (double y = 3.5; y < 6.9; y += 0.1) out.push_back({8.5, y, M_PI / 2});
  for (int k = 1; k <= 9; ++k) out.push_back({8.5, 7.0, M_PI / 2 + k * M_PI / 18});
  for (double x = 8.4; x > 5.0; x -= 0.1) out.push_back({x, 7.0, M_PI});
  const std::vector<int> l2 = AnnotateBehaviors(area, out);
  EXPECT_EQ(l2.front(), static_cast<int>(Behavior::kFindDoor));
  EXPECT_EQ(l2[out.size() / 2], static_cast<int>(Behavior::kTurnLeft));
  EXPECT_EQ(l2.back(), static_cast<int>(Behavior::kCorridorFollow));
}

}  // namespace
}  // namespace gnbench
