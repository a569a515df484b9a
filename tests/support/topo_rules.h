#pragma once
// The paper's rules on a topological map's edges (Sec. III), shared by the demo area's test and
// the map builder's: fd joins a room node to its own door node (3), an edge into a room ends at
// its room node (5), an edge out of a room starts at a door node (6).
#include <gtest/gtest.h>

#include "server/area/topo_map.h"

namespace gnbench::testing {

inline void ExpectRoomEntryAndExitRules(const TopoMap& t) {
  for (const Edge& e : t.edges) {
    const Node& a = t.nodes[e.source];
    const Node& b = t.nodes[e.target];
    if (e.behavior == Behavior::kFindDoor) {
      EXPECT_TRUE(a.kind == NodeKind::kRoom && b.kind == NodeKind::kDoor && a.room == b.room)
          << e.tag;
    }
    const bool a_in_room = a.category == PlaceCategory::kRoom;
    const bool b_in_room = b.category == PlaceCategory::kRoom;
    if (b_in_room && (!a_in_room || a.room != b.room)) {
      EXPECT_EQ(b.kind, NodeKind::kRoom) << a.name << " -> " << b.name;
    }
    if (a_in_room && (!b_in_room || a.room != b.room)) {
      EXPECT_EQ(a.kind, NodeKind::kDoor) << a.name << " -> " << b.name;
    }
  }
}

}  // namespace gnbench::testing
