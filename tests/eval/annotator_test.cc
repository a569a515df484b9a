// The evaluation annotator: hand-placed poses, and edges of node sequences.
#include "server/eval/annotator.h"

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
  EXPECT_EQ(a.AnnotateWithNeighbourRule({7.0, 6.9, 0.0}, N("office_1")),
            NodeAnnotator::kUnlabelled);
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
  EXPECT_EQ(a.Annotate({office.world.x(), office.world.y(), std::atan2(away.y(), away.x())}),
            office.index);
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

}  // namespace
}  // namespace gnbench
