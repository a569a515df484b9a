// The topological map builder (server/area/topo_builder.h) on the demo area and the four shared
// areas: what it builds obeys the paper's six rules, loads as an authors' graph does, is the same
// bytes for the same layers, and plans as the hand-made maps do (server/area/topo_compare.h).
#include "server/area/topo_builder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <set>

#include "server/area/bundle.h"
#include "server/area/topo_compare.h"
#include "tests/support/built_map.h"
#include "tests/support/test_support.h"
#include "tests/support/topo_rules.h"

namespace gnbench {
namespace {

// Rules of Sec. III, as the demo area's test checks them, on a built map.
void ExpectSixRules(const Area& area, const TopoBuildStats& stats) {
  const TopoMap& t = area.topo;
  auto N = [&](int i) -> const Node& { return t.nodes[i]; };
  int rooms_with_node = 0;
  for (const Room& room : area.rooms) {
    if (room.category != PlaceCategory::kRoom) continue;
    const bool doorless =
        std::find(stats.rooms_without_door.begin(), stats.rooms_without_door.end(), room.name) !=
        stats.rooms_without_door.end();
    int own = 0;
    std::vector<int> doors;
    for (const Node& n : t.nodes) {
      if (n.name == room.name) ++own;
      if (n.kind == NodeKind::kDoor && n.room == room.name) doors.push_back(n.index);
    }
    if (doorless) {
      EXPECT_EQ(own, 0) << room.name;
      continue;
    }
    // 1. each room with a door has its own single node, inside the room
    ASSERT_EQ(own, 1) << area.name << " " << room.name;
    ++rooms_with_node;
    ASSERT_EQ(room.node, t.FindNode(room.name));
    EXPECT_EQ(area.RoomAt(N(room.node).world), &room) << area.name << " " << room.name;
    // 2. each door has its own node, in the room; 3. find door joins the room node to it
    ASSERT_FALSE(doors.empty()) << room.name;
    for (int d : doors) {
      EXPECT_EQ(area.RoomAt(N(d).world), &room) << area.name << " " << N(d).name;
      const int e = t.FindEdge(room.node, d);
      ASSERT_GE(e, 0) << room.name;
      EXPECT_EQ(t.edges[e].behavior, Behavior::kFindDoor);
      EXPECT_FALSE(t.out_edges[d].empty()) << N(d).name << " leads nowhere";
    }
  }
  EXPECT_EQ(rooms_with_node, stats.rooms_with_node);
  // 3, 5 and 6 on the edges; entering a room is s, tl or tr, and between corridors cf, tl or tr
  testing::ExpectRoomEntryAndExitRules(t);
  for (const Edge& e : t.edges) {
    const bool a_in_room = N(e.source).category == PlaceCategory::kRoom;
    const bool b_in_room = N(e.target).category == PlaceCategory::kRoom;
    const bool turn = e.behavior == Behavior::kTurnLeft || e.behavior == Behavior::kTurnRight;
    if (b_in_room && !a_in_room) {
      EXPECT_TRUE(turn || e.behavior == Behavior::kStraight) << e.tag;
    }
    if (!a_in_room && !b_in_room) {
      EXPECT_TRUE(turn || e.behavior == Behavior::kCorridorFollow) << e.tag;
    }
  }
  // 4. corridors have two sets of nodes, one per direction: every corridor node has its twin
  // beside it, and a cf edge runs the node's way.
  for (const Node& n : t.nodes) {
    if (n.category == PlaceCategory::kRoom) continue;
    ASSERT_EQ(n.kind, NodeKind::kCorridor) << n.name;
    const int twin = t.Partner(n.index);
    ASSERT_GE(twin, 0) << n.name;
    EXPECT_LT((N(twin).world - n.world).norm(), 0.15) << n.name;
    EXPECT_EQ(N(twin).direction, OppositeDirection(n.direction)) << n.name;
    EXPECT_GT(area.ClearanceAt(n.world), 0.15) << n.name;
    for (int e : t.out_edges[n.index]) {
      if (t.edges[e].behavior != Behavior::kCorridorFollow) continue;
      if (N(t.edges[e].target).kind != NodeKind::kCorridor) continue;
      // the edge runs the way of both of its ends, not against the twins
      const int back = t.FindEdge(t.edges[e].target, n.index);
      EXPECT_TRUE(back < 0 || t.edges[back].behavior != Behavior::kCorridorFollow)
          << n.name << " <-> " << N(t.edges[e].target).name << " both cf";
    }
  }
}

TEST(TopoBuilder, DemoObeysTheRulesAndPlansAsItsOwnMap) {
  testing::TempDir dir;
  TopoBuildStats stats;
  const Area built = testing::BuiltArea(testing::DemoYaml(), dir, {}, &stats);
  ExpectSixRules(built, stats);
  EXPECT_EQ(stats.rooms_with_node, 8);
  EXPECT_TRUE(stats.rooms_without_door.empty());
  const Area own = LoadArea(testing::DemoYaml());
  const TopoComparison c = CompareTopoMaps(built, own, LoadAuthorTasks(testing::DemoTasks()));
  EXPECT_EQ(c.tasks, 24);
  // 23 of 24: office_4 to WC_1 is "fd s" across the corridor on the demo's map; the builder
  // makes no such edge (docs/topo.md) and plans around.
  EXPECT_GE(c.plan_agreement, 0.9) << ToJson(c).dump(1);
  // Doors within 1 m of the hand-made ones, and every edge between matched nodes the same.
  EXPECT_EQ(c.nodes[1].kind, "door");
  EXPECT_EQ(c.nodes[1].matched, 8);
  EXPECT_EQ(c.edges_found, c.comparable_edges);
  EXPECT_EQ(c.behaviors_equal, c.edges_found);
}

TEST(TopoBuilder, SharedAreasObeyTheRules) {
  GNBENCH_REQUIRE_SHARED_MAPS();
  testing::TempDir dir;
  for (const std::string& name : testing::kSharedAreas) {
    TopoBuildStats stats;
    const Area built = testing::BuiltArea(testing::SharedYaml(name), dir, {}, &stats);
    SCOPED_TRACE(name);
    ExpectSixRules(built, stats);
    // Every room of a task gets its node: the authors' tasks all convert and have a plan.
    for (const AuthorTask& task : LoadAuthorTasks(testing::SharedTasks(name))) {
      const ConvertedTask c = ConvertAuthorTask(built, task);
      EXPECT_TRUE(c.error.empty()) << c.error;
      EXPECT_TRUE(c.plan.has_value()) << task.start_room << " -> " << task.end_room;
      EXPECT_EQ(built.topo.nodes[c.start_node].name, task.start_room);
      EXPECT_EQ(built.topo.nodes[c.goal_node].name, task.end_room);
    }
  }
}

TEST(TopoBuilder, SameLayersGiveTheSameBytes) {
  const Area area = LoadArea(testing::DemoYaml(), GraphLoad::kSkip);
  EXPECT_EQ(BuildTopoMap(area).graph.dump(), BuildTopoMap(area).graph.dump());
  if (!testing::HaveSharedMaps()) return;
  const Area a3 = LoadArea(testing::SharedYaml("area_3"), GraphLoad::kSkip);
  EXPECT_EQ(BuildTopoMap(a3).graph.dump(), BuildTopoMap(a3).graph.dump());
}

// No exit edge doubles back past its station (exit_back_angle, docs/topo.md): against the same map
// with every exit kept, area_6's map lacks the exits of office_3's and office_28's doors to the
// stations behind them, and nothing else; the other areas' maps are the same.
TEST(TopoBuilder, NoExitDoublesBackPastItsStation) {
  GNBENCH_REQUIRE_SHARED_MAPS();
  TopoBuildOptions all;
  all.exit_back_angle = 180;
  auto edges = [](const Area& area) {
    std::set<std::string> out;
    for (const Edge& e : area.topo.edges)
      out.insert(area.topo.nodes[e.source].name + " -> " + area.topo.nodes[e.target].name);
    return out;
  };
  for (const std::string name : {"area_1", "area_3", "area_5b", "area_6"}) {
    testing::TempDir kept_dir, every_dir;
    const std::set<std::string> k = edges(testing::BuiltArea(testing::SharedYaml(name), kept_dir));
    const std::set<std::string> e =
        edges(testing::BuiltArea(testing::SharedYaml(name), every_dir, all));
    std::set<std::string> dropped;
    std::set_difference(e.begin(), e.end(), k.begin(), k.end(),
                        std::inserter(dropped, dropped.end()));
    EXPECT_TRUE(std::includes(e.begin(), e.end(), k.begin(), k.end())) << name;
    if (name == "area_6") {
      EXPECT_EQ(dropped, (std::set<std::string>{"office_28_door -> hallway_2-8u",
                                                "office_3_door -> hallway_1-7u"}));
    } else {
      EXPECT_TRUE(dropped.empty()) << name << ": " << *dropped.begin();
    }
  }
}

// Options by name (gnbench-maps topo --param): a named option is set, the rest keep their
// defaults, and a bad name or value is refused with the option and the reason.
TEST(TopoBuilder, OptionsAreSetByName) {
  TopoBuildOptions o;
  SetTopoOption(o, "station_gap", "0.8");
  SetTopoOption(o, "corner_angle", "60");
  EXPECT_DOUBLE_EQ(o.station_gap, 0.8);
  EXPECT_DOUBLE_EQ(o.corner_angle, 60.0);
  EXPECT_DOUBLE_EQ(o.station_offset, TopoBuildOptions{}.station_offset);
  EXPECT_EQ(TopoOptionNames().size(), 20u);
  auto refused = [&](const std::string& name, const std::string& value) -> std::string {
    try {
      SetTopoOption(o, name, value);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "accepted";
  };
  EXPECT_EQ(
      refused("station_gaps", "1").rfind("station_gaps=1: no builder option 'station_gaps'", 0),
      0u);
  EXPECT_EQ(refused("station_gap", "1m"), "station_gap=1m: station_gap takes a number");
  EXPECT_EQ(refused("station_gap", "nan"), "station_gap=nan: station_gap takes a number");
  EXPECT_EQ(refused("station_gap", "-0.5"), "station_gap=-0.5: station_gap is at least 0");
  EXPECT_EQ(refused("u_turn_angle", "190"),
            "u_turn_angle=190: u_turn_angle is an angle of 0 to 180 degrees");
  EXPECT_DOUBLE_EQ(o.station_gap, 0.8);  // nothing refused was set
  EXPECT_DOUBLE_EQ(o.u_turn_angle, TopoBuildOptions{}.u_turn_angle);
}

// The share of the authors' tasks whose plan on the built map has the authors' behaviour
// sequence. The target is 0.90 on every area; it is met on area_3. On the other three it
// is not (docs/topo.md): their bounds here are the figures measured when the builder landed, so
// that a change cannot lose agreement unnoticed.
TEST(TopoBuilder, PlansAgreeWithTheAuthorsMaps) {
  GNBENCH_REQUIRE_SHARED_MAPS();
  const std::vector<std::pair<std::string, double>> floors = {
      {"area_3", 0.90}, {"area_1", 0.86}, {"area_5b", 0.86}, {"area_6", 0.77}};
  testing::TempDir dir;
  for (const auto& [name, floor] : floors) {
    const Area built = testing::BuiltArea(testing::SharedYaml(name), dir);
    const Area authors = LoadArea(testing::SharedYaml(name));
    const TopoComparison c =
        CompareTopoMaps(built, authors, LoadAuthorTasks(testing::SharedTasks(name)));
    EXPECT_EQ(c.tasks, 100) << name;
    EXPECT_EQ(c.tasks_without_built_plan, 0) << name;
    EXPECT_GE(c.plan_agreement, floor) << name;
    // Room and door nodes lie where the authors put theirs.
    EXPECT_GE(c.nodes[0].matched, c.nodes[0].reference * 6 / 10) << name << " rooms";
    EXPECT_GE(c.nodes[1].matched, c.nodes[1].reference / 2) << name << " doors";
    // Edges between matched nodes carry the authors' behaviour.
    EXPECT_GE(c.behaviors_equal, c.comparable_edges * 85 / 100) << name;
  }
}

TEST(TopoCompare, AMapAgainstItselfAgreesEverywhere) {
  const Area demo = LoadArea(testing::DemoYaml());
  const TopoComparison c = CompareTopoMaps(demo, demo, LoadAuthorTasks(testing::DemoTasks()));
  EXPECT_DOUBLE_EQ(c.plan_agreement, 1.0);
  EXPECT_TRUE(c.differences.empty());
  for (const NodeKindScore& s : c.nodes) {
    EXPECT_EQ(s.matched, s.reference) << s.kind;
    EXPECT_EQ(s.built, s.reference) << s.kind;
    EXPECT_DOUBLE_EQ(s.mean_distance_m, 0.0) << s.kind;
  }
  EXPECT_EQ(c.edges_found, static_cast<int>(demo.topo.edges.size()));
}

TEST(TopoCompare, SequencesMergeConsecutiveCorridorFollowing) {
  Plan p;
  p.behaviors = {Behavior::kFindDoor,       Behavior::kTurnLeft,       Behavior::kCorridorFollow,
                 Behavior::kCorridorFollow, Behavior::kCorridorFollow, Behavior::kTurnRight,
                 Behavior::kCorridorFollow, Behavior::kStraight};
  EXPECT_EQ(BehaviorSequence(p), "fd tl cf tr cf s");
  EXPECT_EQ(BehaviorSequence(Plan{}), "");
}

}  // namespace
}  // namespace gnbench
