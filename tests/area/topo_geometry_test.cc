// The builder's fourth stage (topo_geometry.cc): doors attached to the corridors' graph and the
// corners of the corridors' centre lines.
#include <gtest/gtest.h>

#include "server/area/topo_builder_state.h"
#include "tests/area/drawn_area.h"

namespace gnbench {
namespace {

using testing::Drawing;

// A 12 m hallway with offices above its middle; `doors` lists each doorway's first column (1 m
// wide, five characters).
Drawing OfficesOverHallway(const std::vector<int>& doors) {
  Drawing d;
  const std::string wall(60, '#');
  d.rows.push_back(wall);
  for (int i = 0; i < 10; ++i) d.rows.push_back(wall);
  for (int i = 1; i <= 10; ++i) {
    d.rows[i].replace(15, 14, std::string(14, 'o'));
    d.rows[i].replace(30, 14, std::string(14, 'p'));
  }
  std::string door_row = wall;
  for (int c : doors) door_row.replace(c, 5, ".....");
  d.rows.push_back(door_row);
  for (int i = 0; i < 7; ++i) d.rows.push_back("#" + std::string(58, 'h') + "#");
  d.rows.push_back(wall);
  d.rooms = {{'h', "hallway_1"}, {'o', "office_1"}, {'p', "office_2"}};
  return d;
}

topo::Builder Through(const Area& area, const TopoBuildOptions& o) {
  topo::Builder b(area, o);
  b.Label();
  b.FindDoors();
  b.Skeleton();
  b.BuildGraph();
  b.ConnectRegions();
  b.Simplify();
  return b;
}

TEST(TopoGeometry, ADoorMidCorridorSplitsItAtTheDoor) {
  const Drawing d = OfficesOverHallway({20});
  const Area area = testing::DrawnArea(d);
  const TopoBuildOptions o;
  topo::Builder b = Through(area, o);
  ASSERT_EQ(b.doors().size(), 1u);
  b.AttachDoors();
  const topo::Door& door = b.doors()[0];
  ASSERT_GE(door.vertex, 0);
  const topo::Vertex& v = b.vertices()[door.vertex];
  EXPECT_EQ(v.kind, topo::VertexKind::kDoor);
  EXPECT_EQ(v.branches.size(), 2u) << "the hallway, split in two";
  // Below the doorway (characters 20-24: pixel columns 80-99), on the hallway's centre line
  // (characters 12-18: pixel row 61.5).
  EXPECT_GE(v.pos.y(), 20 * d.cell_px);
  EXPECT_LT(v.pos.y(), 25 * d.cell_px);
  EXPECT_NEAR(v.pos.x(), 61.5, 1);
}

TEST(TopoGeometry, DoorsCloserThanDoorMergeShareATransition) {
  // Doorways of the two offices 1.2 m apart (centre to centre) against door_merge 0.7 m, then 1.6
  // m apart against door_merge 2 m: apart, then together.
  for (const double merge : {0.7, 2.0}) {
    SCOPED_TRACE("door_merge " + std::to_string(merge));
    const Drawing d = OfficesOverHallway({24, 32});
    const Area area = testing::DrawnArea(d);
    TopoBuildOptions o;
    o.door_merge = merge;
    topo::Builder b = Through(area, o);
    ASSERT_EQ(b.doors().size(), 2u);
    b.AttachDoors();
    const int v0 = b.doors()[0].vertex, v1 = b.doors()[1].vertex;
    ASSERT_GE(v0, 0);
    ASSERT_GE(v1, 0);
    if (merge < 1.6) {
      EXPECT_NE(v0, v1);
    } else {
      EXPECT_EQ(v0, v1);
      EXPECT_EQ(b.vertices()[v0].doors.size(), 2u);
    }
  }
}

// A hallway 1.4 m wide from an office's doorway at its west end, east for 4.4 m, then (with
// `elbow`) south for 5 m to a second office's doorway; else east on to the second office.
Drawing Hallway(bool elbow) {
  Drawing d;
  d.rows.push_back(std::string(40, '#'));
  for (int i = 1; i <= 7; ++i) {
    const char door = i == 1 || i == 7 ? '#' : '.';
    d.rows.push_back("#" + std::string(8, 'o') + door + std::string(22, 'h') +
                     (elbow ? std::string(8, '#') : door + std::string(6, 'p') + "#"));
  }
  if (elbow) {
    for (int i = 0; i < 25; ++i)
      d.rows.push_back(std::string(25, '#') + std::string(7, 'h') + std::string(8, '#'));
    d.rows.push_back(std::string(26, '#') + "....." + std::string(9, '#'));
    for (int i = 0; i < 8; ++i)
      d.rows.push_back(std::string(20, '#') + std::string(16, 'p') + std::string(4, '#'));
  }
  d.rows.push_back(std::string(40, '#'));
  d.rooms = {{'h', "hallway_1"}, {'o', "office_1"}, {'p', "office_2"}};
  return d;
}

TEST(TopoGeometry, AnLShapedHallwayHasACornerAtItsElbow) {
  const Drawing d = Hallway(true);
  const Area area = testing::DrawnArea(d);
  const TopoBuildOptions o;
  topo::Builder b = Through(area, o);
  b.AttachDoors();
  b.SplitCorners();
  int corners = 0;
  for (const topo::Vertex& v : b.vertices()) {
    if (!v.alive || v.kind != topo::VertexKind::kCorner) continue;
    ++corners;
    // The legs' centre lines meet at character (4, 28): pixel (18, 114).
    EXPECT_NEAR(v.pos.x(), 18, 8);
    EXPECT_NEAR(v.pos.y(), 114, 8);
    EXPECT_EQ(v.branches.size(), 2u);
  }
  EXPECT_EQ(corners, 1);
  for (const topo::Door& door : b.doors()) EXPECT_GE(door.vertex, 0) << "both doors attached";
  // A straight hallway between the same two offices has none.
  const Area line = testing::DrawnArea(Hallway(false));
  topo::Builder s = Through(line, o);
  s.AttachDoors();
  s.SplitCorners();
  int alive = 0;
  for (const topo::Vertex& v : s.vertices()) {
    alive += v.alive;
    EXPECT_NE(v.kind, topo::VertexKind::kCorner);
  }
  EXPECT_GE(alive, 2);
}

}  // namespace
}  // namespace gnbench
