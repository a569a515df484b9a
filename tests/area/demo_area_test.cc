// The project's own demo area: it loads, holds what a benchmark area needs, obeys the paper's six
// topological-map rules, and is exactly what its generator writes. These tests never skip.
#include <gtest/gtest.h>

#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "server/area/bundle.h"
#include "server/area/planner.h"
#include "tests/support/test_support.h"
#include "tests/support/topo_rules.h"

namespace gnbench {
namespace {
namespace fs = std::filesystem;

class DemoArea : public ::testing::Test {
 protected:
  void SetUp() override { area_ = LoadArea(testing::DemoYaml()); }
  const Node& N(int i) const { return area_.topo.nodes[i]; }
  Area area_;
};

TEST_F(DemoArea, HasCorridorsJunctionRoomsDoorsAndClutter) {
  int hallways = 0, rooms = 0;
  for (const Room& r : area_.rooms) (r.category == PlaceCategory::kHallway ? hallways : rooms) += 1;
  EXPECT_GE(hallways, 2);
  EXPECT_GE(rooms, 6);
  // A junction: a corridor node with edges to two other corridors' nodes or a turn into another
  // corridor.
  bool junction = false;
  for (const Edge& e : area_.topo.edges) {
    const Node& a = N(e.source);
    const Node& b = N(e.target);
    if (a.kind == NodeKind::kCorridor && b.kind == NodeKind::kCorridor && a.room != b.room)
      junction = true;
  }
  EXPECT_TRUE(junction);
  int furniture = 0, walls = 0, overhead = 0;
  for (int r = 0; r < area_.rows; ++r) {
    for (int c = 0; c < area_.cols; ++c) {
      const bool occupied = area_.obstacles.at(r, c) == Cell::kOccupied;
      furniture += occupied && !area_.walls.at(r, c);
      walls += occupied && area_.walls.at(r, c);
      overhead += area_.clutter.at(r, c) && area_.obstacles.at(r, c) == Cell::kFree;
    }
  }
  EXPECT_GT(furniture, 500);
  EXPECT_GT(walls, 2000);
  EXPECT_GT(overhead, 50) << "the overhead sign (clutter seen from above, free at robot height)";
  for (Behavior b : kAllBehaviors) EXPECT_GT(area_.topo.CountBehavior(b), 0) << BehaviorName(b);
}

TEST_F(DemoArea, ObeysTheSixRules) {
  const TopoMap& t = area_.topo;
  for (const Room& room : area_.rooms) {
    if (room.category != PlaceCategory::kRoom) continue;
    // 1. each room has its own single node, inside the room
    int own = 0;
    std::vector<int> doors;
    for (const Node& n : t.nodes) {
      if (n.name == room.name) ++own;
      if (n.kind == NodeKind::kDoor && n.room == room.name) doors.push_back(n.index);
    }
    ASSERT_EQ(own, 1) << room.name;
    ASSERT_EQ(room.node, t.FindNode(room.name));
    EXPECT_EQ(area_.RoomAt(N(room.node).world), &room) << room.name;
    // 2. each door has its own node
    ASSERT_FALSE(doors.empty()) << room.name;
    for (int d : doors) {
      // 3. find door connects the room node to its door node
      const int e = t.FindEdge(room.node, d);
      ASSERT_GE(e, 0) << room.name;
      EXPECT_EQ(t.edges[e].behavior, Behavior::kFindDoor);
    }
  }
  // 3, 5 and 6 on the edges
  testing::ExpectRoomEntryAndExitRules(t);
  // 4. corridors have two sets of nodes, one per direction: every corridor node has a twin, and
  // the cf edges of a set all run one way.
  for (const Node& n : t.nodes) {
    if (n.category == PlaceCategory::kRoom) continue;
    ASSERT_EQ(n.kind, NodeKind::kCorridor) << n.name;
    const int twin = t.Partner(n.index);
    ASSERT_GE(twin, 0) << n.name;
    EXPECT_LT((N(twin).world - n.world).norm(), 0.5) << n.name;
    for (int e : t.out_edges[n.index]) {
      if (t.edges[e].behavior != Behavior::kCorridorFollow) continue;
      const Eigen::Vector2d axis = n.direction == 'r'   ? Eigen::Vector2d(1, 0)
                                   : n.direction == 'l' ? Eigen::Vector2d(-1, 0)
                                   : n.direction == 'u' ? Eigen::Vector2d(0, 1)
                                                        : Eigen::Vector2d(0, -1);
      EXPECT_GT((N(t.edges[e].target).world - n.world).normalized().dot(axis), 0.99) << n.name;
    }
  }
}

TEST_F(DemoArea, EveryRoomReachesEveryRoom) {
  const TopoMap& t = area_.topo;
  for (const Room& a : area_.rooms) {
    if (a.node < 0) continue;
    for (const Room& b : area_.rooms) {
      if (b.node < 0) continue;
      EXPECT_TRUE(PlanPath(t, a.node, b.node).has_value()) << a.name << " -> " << b.name;
    }
  }
}

TEST_F(DemoArea, NodesHaveClearanceAndTurnsPointTheRightWay) {
  for (const Node& n : area_.topo.nodes) {
    EXPECT_EQ(area_.CellAt(n.world), Cell::kFree) << n.name;
    EXPECT_GE(area_.ClearanceAt(n.world), 0.3) << n.name;
  }
  // tl turns counter-clockwise, tr clockwise: compare the heading into the source node with the
  // edge's heading (for turns that leave a corridor node, the corridor's direction).
  for (const Edge& e : area_.topo.edges) {
    if (e.behavior != Behavior::kTurnLeft && e.behavior != Behavior::kTurnRight) continue;
    const Node& s = N(e.source);
    Eigen::Vector2d in;
    if (s.kind == NodeKind::kCorridor) {
      in = s.direction == 'r'   ? Eigen::Vector2d(1, 0)
           : s.direction == 'l' ? Eigen::Vector2d(-1, 0)
           : s.direction == 'u' ? Eigen::Vector2d(0, 1)
                                : Eigen::Vector2d(0, -1);
    } else {  // a door node: facing out of its room, away from the room node
      in = (s.world - N(area_.topo.FindNode(s.room)).world).normalized();
    }
    const Eigen::Vector2d out = N(e.target).world - s.world;
    const double cross = in.x() * out.y() - in.y() * out.x();
    EXPECT_EQ(cross > 0, e.behavior == Behavior::kTurnLeft)
        << e.tag << " " << s.name << " -> " << N(e.target).name;
  }
}

std::string Slurp(const fs::path& p) { return testing::ReadFile(p); }

TEST_F(DemoArea, IsWhatTheGeneratorWrites) {
  testing::TempDir tmp;
  const fs::path gen = testing::BinaryDir() / "gnbench-make-demo-area";
  const auto r = testing::RunCommand(gen.string() + " --out " + tmp.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path committed = testing::SourceDir() / "maps" / "demo";
  for (const char* f : {"demo.yaml", "demo.png", "demo_graph_v1.json", "demo_tasks.json"}) {
    EXPECT_EQ(Slurp(tmp.path() / f), Slurp(committed / f))
        << f << " differs: rerun gnbench-make-demo-area";
  }
  // The .mat header holds a creation date; compare its content instead.
  const Area fresh = LoadArea((tmp.path() / "demo.yaml").string());
  EXPECT_EQ(fresh.walls.data, area_.walls.data);
  EXPECT_EQ(fresh.clutter.data, area_.clutter.data);
  EXPECT_EQ(fresh.semantic.data, area_.semantic.data);
  ASSERT_EQ(fresh.rooms.size(), area_.rooms.size());
  for (size_t i = 0; i < fresh.rooms.size(); ++i) {
    EXPECT_EQ(fresh.rooms[i].name, area_.rooms[i].name);
    EXPECT_EQ(fresh.rooms[i].bbox_min, area_.rooms[i].bbox_min);
    EXPECT_EQ(fresh.rooms[i].bbox_max, area_.rooms[i].bbox_max);
  }
}

}  // namespace
}  // namespace gnbench
