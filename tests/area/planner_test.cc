// Shortest plans against an independent BFS, and the authors' task conversion.
#include "server/area/planner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <random>

#include "server/area/bundle.h"
#include "server/area/tasks.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

// Hop distances from `start` over the graph json's directed edges, written without the planner.
std::vector<int> IndependentBfs(const TopoMap& topo, int start) {
  std::vector<std::vector<int>> adj(topo.nodes.size());
  for (const Edge& e : topo.edges) adj[e.source].push_back(e.target);
  std::vector<int> dist(topo.nodes.size(), -1);
  std::deque<int> q{start};
  dist[start] = 0;
  while (!q.empty()) {
    const int n = q.front();
    q.pop_front();
    for (int m : adj[n]) {
      if (dist[m] < 0) {
        dist[m] = dist[n] + 1;
        q.push_back(m);
      }
    }
  }
  return dist;
}

void ExpectValidPlan(const TopoMap& topo, const Plan& plan, int start, int goal) {
  ASSERT_FALSE(plan.nodes.empty());
  EXPECT_EQ(plan.nodes.front(), start);
  EXPECT_EQ(plan.nodes.back(), goal);
  ASSERT_EQ(plan.edges.size() + 1, plan.nodes.size());
  ASSERT_EQ(plan.behaviors.size(), plan.edges.size());
  double length = 0;
  for (size_t i = 0; i < plan.edges.size(); ++i) {
    const Edge& e = topo.edges[plan.edges[i]];
    EXPECT_EQ(e.source, plan.nodes[i]);
    EXPECT_EQ(e.target, plan.nodes[i + 1]);
    EXPECT_EQ(e.behavior, plan.behaviors[i]);
    length += (topo.nodes[e.target].world - topo.nodes[e.source].world).norm();
  }
  EXPECT_NEAR(plan.length_m, length, 1e-9);
}

void CheckRandomPairs(const Area& area, int pairs, unsigned seed) {
  const TopoMap& topo = area.topo;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(topo.nodes.size()) - 1);
  int unreachable = 0;
  for (int i = 0; i < pairs; ++i) {
    const int s = pick(rng), g = pick(rng);
    const std::vector<int> dist = IndependentBfs(topo, s);
    const auto plan = PlanPath(topo, s, g);
    if (dist[g] < 0) {
      EXPECT_FALSE(plan.has_value()) << topo.nodes[s].name << " -> " << topo.nodes[g].name;
      ++unreachable;
      continue;
    }
    ASSERT_TRUE(plan.has_value()) << topo.nodes[s].name << " -> " << topo.nodes[g].name;
    ExpectValidPlan(topo, *plan, s, g);
    EXPECT_EQ(static_cast<int>(plan->edges.size()), dist[g]) << "a shorter path exists";
  }
  std::printf("%s: %d random pairs, %d unreachable\n", area.name.c_str(), pairs, unreachable);
}

class SharedPlans : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    GNBENCH_REQUIRE_SHARED_MAPS();
    area_ = LoadArea(testing::SharedYaml(GetParam()));
  }
  Area area_;
};

TEST_P(SharedPlans, RandomPairsAreShortestValidPaths) { CheckRandomPairs(area_, 500, 2024); }

TEST_P(SharedPlans, PlansDoNotDependOnFileOrder) {
  // Reverse the order of nodes and edges; the tie-break must pick the same plan by name.
  Area shuffled = area_;
  TopoMap& t = shuffled.topo;
  const int n = static_cast<int>(t.nodes.size());
  std::reverse(t.nodes.begin(), t.nodes.end());
  for (int i = 0; i < n; ++i) t.nodes[i].index = i;
  std::reverse(t.edges.begin(), t.edges.end());
  for (size_t i = 0; i < t.edges.size(); ++i) {
    t.edges[i].index = static_cast<int>(i);
    t.edges[i].source = n - 1 - t.edges[i].source;
    t.edges[i].target = n - 1 - t.edges[i].target;
  }
  t.Index();
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> pick(0, n - 1);
  for (int i = 0; i < 200; ++i) {
    const int s = pick(rng), g = pick(rng);
    const auto a = PlanPath(area_.topo, s, g);
    const auto b = PlanPath(t, n - 1 - s, n - 1 - g);
    ASSERT_EQ(a.has_value(), b.has_value());
    if (!a) continue;
    ASSERT_EQ(a->nodes.size(), b->nodes.size());
    for (size_t k = 0; k < a->nodes.size(); ++k) {
      EXPECT_EQ(area_.topo.nodes[a->nodes[k]].name, t.nodes[b->nodes[k]].name);
    }
  }
}

TEST_P(SharedPlans, AuthorsTasksConvert) {
  const auto tasks = LoadAuthorTasks(testing::SharedTasks(GetParam()));
  int with_plan = 0;
  for (const AuthorTask& t : tasks) {
    const ConvertedTask c = ConvertAuthorTask(area_, t);
    ASSERT_TRUE(c.error.empty()) << "task " << t.index << ": " << c.error;
    ASSERT_GE(c.start_node, 0);
    ASSERT_GE(c.goal_node, 0);
    // A room with its own node starts there.
    if (area_.topo.FindNode(t.start_room) >= 0) {
      EXPECT_EQ(area_.topo.nodes[c.start_node].name, t.start_room);
    }
    if (area_.topo.FindNode(t.end_room) >= 0) {
      EXPECT_EQ(area_.topo.nodes[c.goal_node].name, t.end_room);
    }
    // A door node is never an end: it is replaced by its room node.
    if (area_.topo.FindNode(area_.topo.nodes[c.start_node].room) >= 0) {
      EXPECT_NE(area_.topo.nodes[c.start_node].kind, NodeKind::kDoor);
    }
    const Eigen::Vector2d p = area_.PixelToWorld(t.start_px.row, t.start_px.col);
    EXPECT_DOUBLE_EQ(c.start_pose.x, p.x());
    EXPECT_DOUBLE_EQ(c.start_pose.y, p.y());
    EXPECT_LE(std::abs(c.start_pose.yaw), M_PI + 1e-12);
    if (c.plan) {
      ++with_plan;
      ExpectValidPlan(area_.topo, *c.plan, c.start_node, c.goal_node);
    }
  }
  std::printf("%s: %d of %zu authors' tasks have a plan\n", GetParam().c_str(), with_plan,
              tasks.size());
  EXPECT_GE(with_plan, 95);  // maps README: all or nearly all
}

INSTANTIATE_TEST_SUITE_P(Areas, SharedPlans, ::testing::ValuesIn(testing::kSharedAreas));

TEST(DemoPlans, RandomPairsAreShortestValidPaths) {
  CheckRandomPairs(LoadArea(testing::DemoYaml()), 500, 99);
}

TEST(DemoPlans, KnownPlan) {
  const Area area = LoadArea(testing::DemoYaml());
  const TopoMap& t = area.topo;
  // office_1 (south-west) to WC_1 (off hallway_2): out of the door, right, three corridor nodes
  // east along hallway_1 (x = 4.7, 7.3, 9.7, 10.8 m), left
  // into hallway_2, right into WC_1.
  const auto plan = PlanPath(t, t.FindNode("office_1"), t.FindNode("WC_1"));
  ASSERT_TRUE(plan.has_value());
  std::string behaviours;
  for (Behavior b : plan->behaviors) behaviours += std::string(BehaviorName(b)) + " ";
  EXPECT_EQ(behaviours, "fd tr cf cf cf tl cf tr ");
  EXPECT_EQ(t.nodes[plan->nodes[1]].name, "office_1_door");
  // A node reaches itself with an empty plan.
  const auto self = PlanPath(t, 3, 3);
  ASSERT_TRUE(self.has_value());
  EXPECT_EQ(self->nodes.size(), 1u);
  EXPECT_TRUE(self->edges.empty());
}

TEST(DemoPlans, UnreachableIsReported) {
  Area area = LoadArea(testing::DemoYaml());
  TopoMap& t = area.topo;
  // Cut every edge into office_2: nothing reaches it any more.
  const int office_2 = t.FindNode("office_2");
  t.edges.erase(std::remove_if(t.edges.begin(), t.edges.end(),
                               [&](const Edge& e) { return e.target == office_2; }),
                t.edges.end());
  for (size_t i = 0; i < t.edges.size(); ++i) t.edges[i].index = static_cast<int>(i);
  t.Index();
  EXPECT_FALSE(PlanPath(t, t.FindNode("office_1"), office_2).has_value());
  EXPECT_TRUE(PlanPath(t, office_2, t.FindNode("office_1")).has_value());
}

TEST(DemoPlans, StandardSuiteConverts) {
  const Area area = LoadArea(testing::DemoYaml());
  const auto tasks = LoadAuthorTasks(testing::DemoTasks());
  ASSERT_EQ(tasks.size(), 24u);
  for (const AuthorTask& t : tasks) {
    const ConvertedTask c = ConvertAuthorTask(area, t);
    ASSERT_TRUE(c.error.empty()) << c.error;
    ASSERT_TRUE(c.plan.has_value()) << t.index;
    EXPECT_EQ(area.topo.nodes[c.start_node].name, t.start_room);
    EXPECT_EQ(area.topo.nodes[c.goal_node].name, t.end_room);
    const double d = WrapAngle(c.start_pose.yaw - area.topo.edges[c.plan->edges[0]].heading);
    EXPECT_LE(std::abs(d), 20 * M_PI / 180 + 1e-9);
  }
}

TEST(Tasks, CorridorPairTwinWithTheShorterPlanIsTaken) {
  const Area area = LoadArea(testing::DemoYaml());
  const TopoMap& t = area.topo;
  // A task whose start room has no node: the nearest node is a corridor node; of it and its twin
  // the one with the shorter plan to the goal is used.
  const Node& r = t.nodes[t.FindNode("hallway_1-5r")];
  AuthorTask task;
  task.start_room = "hallway_1";
  task.end_room = "office_1";
  task.start_px = area.WorldToPixel(r.world);
  task.end_px = area.WorldToPixel(t.nodes[t.FindNode("office_1")].world);
  const ConvertedTask c = ConvertAuthorTask(area, task);
  ASSERT_TRUE(c.plan.has_value());
  const int twin = t.Partner(t.FindNode("hallway_1-5r"));
  ASSERT_GE(twin, 0);
  const auto via_r = PlanPath(t, t.FindNode("hallway_1-5r"), t.FindNode("office_1"));
  const auto via_l = PlanPath(t, twin, t.FindNode("office_1"));
  ASSERT_TRUE(via_l.has_value());
  const size_t best = std::min(via_r ? via_r->edges.size() : 999, via_l->edges.size());
  EXPECT_EQ(c.plan->edges.size(), best);
  EXPECT_EQ(t.nodes[c.start_node].name, "hallway_1-5l");  // westbound reaches office_1 sooner
}

}  // namespace
}  // namespace gnbench
