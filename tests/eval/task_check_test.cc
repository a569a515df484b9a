// Runnable tasks: every task the shipped suites hold passes the check, and each way a start can be
// wrong (in another room, in a wall, off the map, not finite, no plan) is refused with its field.
#include "server/eval/task_check.h"

#include <gtest/gtest.h>

#include <cmath>

#include "server/area/bundle.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

// Every authors' task and 300 random tasks of each start placement pass.
void ExpectSuitesRunnable(const std::string& yaml, const std::string& tasks_json) {
  const Area area = LoadArea(yaml);
  Sim sim(CompiledScene::Compile(area));
  const std::vector<NavTask> authors = AuthorsTasks(area, tasks_json);
  ASSERT_FALSE(authors.empty());
  for (const NavTask& t : authors) EXPECT_EQ(TaskProblem(area, sim, t), "") << t.source;
  // Room starts are drawn clear of obstacles; a room node may lie in a wall (one on area_1, area_3
  // and area_6 does), so node starts need the check as the draws' filter, and pass with it.
  for (StartPlacement p : {StartPlacement::kNode, StartPlacement::kRoom}) {
    RandomTaskFilter f;
    f.start = p;
    f.runnable = [&](const NavTask& t) { return TaskProblem(area, sim, t).empty(); };
    for (const NavTask& t : RandomTasks(area, 300, 11, f))
      EXPECT_EQ(TaskProblem(area, sim, t), "") << t.source;
  }
}

TEST(TaskCheck, TheDemoSuitesAreRunnable) {
  ExpectSuitesRunnable(testing::DemoYaml(), testing::DemoTasks());
}

TEST(TaskCheck, TheSharedAreasSuitesAreRunnable) {
  GNBENCH_REQUIRE_SHARED_MAPS();
  {  // Without the filter, area_3's node starts include one in a wall: what the filter is for.
    const Area area = LoadArea(testing::SharedYaml("area_3"));
    Sim sim(CompiledScene::Compile(area));
    int refused = 0;
    for (const NavTask& t : RandomTasks(area, 300, 11))
      refused += !TaskProblem(area, sim, t).empty();
    EXPECT_GT(refused, 0);
  }
  for (const std::string& a : testing::kSharedAreas) {
    SCOPED_TRACE(a);
    ExpectSuitesRunnable(testing::SharedYaml(a), testing::SharedTasks(a));
  }
}

TEST(TaskCheck, EachWrongStartIsRefusedNamingItsField) {
  const Area area = LoadArea(testing::DemoYaml());
  Sim sim(CompiledScene::Compile(area));
  const NavTask good = AuthorsTasks(area, testing::DemoTasks()).at(0);
  ASSERT_EQ(TaskProblem(area, sim, good), "");
  const int goal = area.topo.FindNode(good.goal_node);
  ASSERT_GE(goal, 0);

  // Started on the goal: the room is the goal's, not the start node's.
  NavTask t = good;
  t.start.x = area.topo.nodes[goal].world.x();
  t.start.y = area.topo.nodes[goal].world.y();
  std::string p = TaskProblem(area, sim, t);
  EXPECT_EQ(p.rfind("start: ", 0), 0u) << p;
  EXPECT_NE(p.find("not in " + area.topo.nodes[area.topo.FindNode(good.start_node)].room),
            std::string::npos)
      << p;

  // In a wall of its own room: the first occupied cell of the room's semantic layer.
  const Room* room = area.FindRoom(area.topo.nodes[area.topo.FindNode(good.start_node)].room);
  ASSERT_NE(room, nullptr);
  bool placed = false;
  for (int r = room->bbox_min.row; r <= room->bbox_max.row && !placed; ++r) {
    for (int c = room->bbox_min.col; c <= room->bbox_max.col && !placed; ++c) {
      if (area.semantic.at(r, c) != room->id || area.obstacles.at(r, c) != Cell::kOccupied)
        continue;
      const Eigen::Vector2d w = area.PixelToWorld(r, c);
      t = good;
      t.start.x = w.x();
      t.start.y = w.y();
      placed = area.RoomAt(w) == room;
    }
  }
  ASSERT_TRUE(placed) << "no occupied cell in " << room->name;
  p = TaskProblem(area, sim, t);
  EXPECT_NE(p.find("in collision with"), std::string::npos) << p;

  t = good;
  t.start.yaw = NAN;
  EXPECT_EQ(TaskProblem(area, sim, t).rfind("plan: ", 0), 0u);  // ResolveTask's finite check
  t = good;
  t.plan.clear();
  EXPECT_NE(TaskProblem(area, sim, t).find("no plan"), std::string::npos);
  t = good;
  t.start.x = 1e9;
  EXPECT_NE(TaskProblem(area, sim, t).find("outside every room"), std::string::npos);
}

TEST(TaskCheck, AnyFiniteYawHasOneNormalisedValue) {
  EXPECT_DOUBLE_EQ(NormalisedYaw(0.5), 0.5);
  EXPECT_NEAR(NormalisedYaw(0.5 + 8 * M_PI), 0.5, 1e-12);
  for (double y : {1e300, -1e300, 7e15, 3 * M_PI}) {
    const double n = NormalisedYaw(y);
    EXPECT_TRUE(std::isfinite(n)) << y;
    EXPECT_LE(std::abs(n), M_PI) << y;
    EXPECT_EQ(NormalisedYaw(y), n);
  }
}

}  // namespace
}  // namespace gnbench
