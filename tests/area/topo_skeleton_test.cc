// The builder's second stage (topo_skeleton.cc): the corridors' cells, their centre lines thinned
// per corridor room, and the graph of branches and vertices traced along them.
#include <gtest/gtest.h>

#include <set>

#include "server/area/topo_builder_state.h"
#include "tests/area/drawn_area.h"

namespace gnbench {
namespace {

using testing::CellCentre;
using testing::Drawing;

// A hallway 1.4 m wide and 7.6 m long between walls; `inside` is drawn over its middle row of
// characters (furniture, another room's letter).
Drawing Hallway(const std::string& middle = "") {
  Drawing d;
  d.rows.push_back(std::string(40, '#'));
  for (int i = 0; i < 7; ++i) d.rows.push_back("#" + std::string(38, 'h') + "#");
  d.rows.push_back(std::string(40, '#'));
  if (!middle.empty()) {
    for (int i = 3; i <= 5; ++i) d.rows[i].replace(20 - middle.size() / 2, middle.size(), middle);
  }
  d.rooms = {{'h', "hallway_1"}, {'k', "hallway_2"}};
  return d;
}

topo::Builder Through(const Area& area, const TopoBuildOptions& o, bool graph) {
  topo::Builder b(area, o);
  b.Label();
  b.FindDoors();
  b.Skeleton();
  if (graph) b.BuildGraph();
  return b;
}

std::vector<Pixel> SkeletonPixels(const topo::Builder& b) {
  std::vector<Pixel> out;
  for (int r = 0; r < b.skeleton().rows; ++r)
    for (int c = 0; c < b.skeleton().cols; ++c)
      if (b.skeleton().at(r, c)) out.push_back({r, c});
  return out;
}

TEST(TopoSkeleton, AStraightHallwayThinsToItsCentreLine) {
  const Drawing d = Hallway();
  const Area area = testing::DrawnArea(d);
  const TopoBuildOptions o;
  const topo::Builder b = Through(area, o, false);
  const std::vector<Pixel> line = SkeletonPixels(b);
  ASSERT_GT(line.size(), 100u);
  std::set<int> rows;
  for (const Pixel& p : line) rows.insert(p.row);
  // The hallway's pixel rows 4-31: its centre line on row 17 or 18, one pixel thick.
  EXPECT_EQ(rows.size(), 1u);
  EXPECT_GE(*rows.begin(), 17);
  EXPECT_LE(*rows.begin(), 18);
  const Pixel centre = CellCentre(d, 4, 20);
  EXPECT_TRUE(b.corridor().at(centre.row, centre.col));
  EXPECT_EQ(b.region().at(centre.row, centre.col), 0);
}

TEST(TopoSkeleton, OneBranchBetweenTheHallwaysTwoEnds) {
  const Area area = testing::DrawnArea(Hallway());
  const TopoBuildOptions o;
  const topo::Builder b = Through(area, o, true);
  ASSERT_EQ(b.branches().size(), 1u);
  ASSERT_EQ(b.vertices().size(), 2u);
  const topo::Branch& br = b.branches()[0];
  EXPECT_EQ(b.vertices()[br.a].branches.size(), 1u);
  EXPECT_EQ(b.vertices()[br.b].branches.size(), 1u);
  // 7.6 m between the walls, less the clearance at each end and the thinning's rounding.
  EXPECT_GT(br.length(), 6.0);
  EXPECT_LT(br.length(), 7.6);
  EXPECT_EQ(br.path.size(), br.arc.size());
}

TEST(TopoSkeleton, FurnitureDoesNotShapeTheCorridor) {
  // A 0.4 x 0.6 m table in the middle: the corridor is its walls' shape, furniture and all.
  const Drawing d = Hallway("HH");
  const Area area = testing::DrawnArea(d);
  const Pixel table = CellCentre(d, 4, 20);
  ASSERT_EQ(area.obstacles.at(table.row, table.col), Cell::kOccupied);
  const TopoBuildOptions o;
  const topo::Builder b = Through(area, o, true);
  EXPECT_TRUE(b.corridor().at(table.row, table.col));
  EXPECT_EQ(b.branches().size(), 1u);
}

TEST(TopoSkeleton, ASmallWallIslandIsFilledNotWalkedAround) {
  // A 0.4 x 0.6 m pillar of wall: its footprint grown by the clearance is well under 4 m^2.
  const Drawing d = Hallway("##");
  const Area area = testing::DrawnArea(d);
  const Pixel pillar = CellCentre(d, 4, 20);
  ASSERT_TRUE(area.walls.at(pillar.row, pillar.col));
  const TopoBuildOptions o;
  const topo::Builder b = Through(area, o, true);
  EXPECT_TRUE(b.corridor().at(pillar.row, pillar.col));
  EXPECT_EQ(b.branches().size(), 1u) << "one centre line, not a loop around the pillar";
  // With holes kept (max_hole_area 0), the centre line goes round the pillar on both sides.
  TopoBuildOptions keep = o;
  keep.max_hole_area = 0;
  const topo::Builder k = Through(area, keep, true);
  EXPECT_FALSE(k.corridor().at(pillar.row, pillar.col));
  EXPECT_GE(k.branches().size(), 4u) << "two ends and the two sides of the loop";
  bool above = false, below = false;
  for (const Pixel& p : SkeletonPixels(k)) {
    if (p.col != pillar.col) continue;
    above = above || p.row < pillar.row;
    below = below || p.row > pillar.row;
  }
  EXPECT_TRUE(above && below);
}

TEST(TopoSkeleton, EachCorridorRoomIsThinnedOnItsOwn) {
  // The hallway's east half is another hallway: two regions, a centre line in each, apart.
  Drawing d = Hallway();
  for (int i = 1; i <= 7; ++i) d.rows[i].replace(20, 19, std::string(19, 'k'));
  const Area area = testing::DrawnArea(d);
  const TopoBuildOptions o;
  const topo::Builder b = Through(area, o, true);
  const Pixel west = CellCentre(d, 4, 10), east = CellCentre(d, 4, 30);
  EXPECT_EQ(b.region().at(west.row, west.col), 0);
  EXPECT_EQ(b.region().at(east.row, east.col), 1);
  ASSERT_EQ(b.branches().size(), 2u);
  for (const Pixel& p : SkeletonPixels(b)) {
    EXPECT_NE(p.col, 20 * d.cell_px) << "no centre line on the border between the rooms";
    EXPECT_NE(p.col, 20 * d.cell_px - 1);
  }
}

}  // namespace
}  // namespace gnbench
