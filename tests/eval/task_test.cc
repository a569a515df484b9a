// Task lists: seeded random tasks, their filters and starts, replay through JSON.
#include "server/eval/task.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "server/area/bundle.h"
#include "tests/support/episodes.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

using testing::ConstantAgent;
using testing::DemoEval;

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
    const double d =
        std::abs(std::remainder(t.start.yaw - area_.topo.edges[r.plan.edges[0]].heading, 2 * M_PI));
    EXPECT_LE(d, 20 * M_PI / 180 + 1e-9);
  }
  // Replay: the JSON reads back into the same tasks, bit for bit.
  const auto back = TasksFromJson(TasksToJson(a), "round trip");
  EXPECT_EQ(TasksToJson(back), TasksToJson(a));
  RandomTaskFilter f;
  f.difficulty = Difficulty::kII;
  EXPECT_THROW(RandomTasks(area_, 3, 1, f),
               std::invalid_argument);  // the demo has no 11-node plans
  f = {};
  f.min_plan_nodes = 7;
  for (const NavTask& t : RandomTasks(area_, 5, 1, f)) EXPECT_GE(t.plan.size(), 7u);
  EXPECT_THROW(TasksFromJson("{\"tasks\": [{\"start\": {\"x\": 1}}]}", "bad.json"),
               std::invalid_argument);
  try {
    TasksFromJson("{\"tasks\": [{\"start\": {\"x\": 1, \"y\": 2, \"yaw\": 0}, \"start_node\": 3}]}",
                  "bad.json");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json: tasks[0].start_node"), std::string::npos)
        << e.what();
  }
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
    for (const NavTask& t : AuthorsTasks(area, testing::SharedTasks(name)))
      authors.push_back(door_distance(t));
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
      const double d = std::abs(
          std::remainder(t.start.yaw - area.topo.edges[r.plan.edges[0]].heading, 2 * M_PI));
      EXPECT_LE(d, 20 * M_PI / 180 + 1e-9);
      ours.push_back(door_distance(t));
    }
    for (const NavTask& t : node) {
      const Eigen::Vector2d at = area.topo.nodes[area.topo.FindNode(t.start_node)].world;
      EXPECT_EQ(t.start.x, at.x());
      EXPECT_EQ(t.start.y, at.y());
    }
    std::printf(
        "%s: median start-to-door distance %.2f m (authors' tasks) vs %.2f m (room starts)\n", name,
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
    EXPECT_NE(std::string(e.what()).find("--starts: 'node' or 'room', got 'door'"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace gnbench
