// The builder's third stage (topo_regions.cc): the corridor rooms' graphs joined where the rooms
// meet, open spaces crossed in straight lines, and the graph simplified.
#include <gtest/gtest.h>

#include "server/area/topo_builder_state.h"
#include "tests/area/drawn_area.h"

namespace gnbench {
namespace {

using testing::CellCentre;
using testing::Drawing;

// Three rooms side by side along one 1.4 m wide space: `a`, `b` and `c`, 2.6 m each.
Drawing Row(const std::map<char, std::string>& rooms) {
  Drawing d;
  d.rows.push_back(std::string(41, '#'));
  for (int i = 0; i < 7; ++i)
    d.rows.push_back("#" + std::string(13, 'a') + std::string(13, 'b') + std::string(13, 'c') +
                     "#");
  d.rows.push_back(std::string(41, '#'));
  d.rooms = rooms;
  return d;
}

topo::Builder Graph(const Area& area, const TopoBuildOptions& o) {
  topo::Builder b(area, o);
  b.Label();
  b.FindDoors();
  b.Skeleton();
  b.BuildGraph();
  return b;
}

int Alive(const topo::Builder& b) {
  int n = 0;
  for (const topo::Branch& br : b.branches()) n += br.alive;
  return n;
}

TEST(TopoRegions, HallwaysThatMeetAreJoinedThroughTheirOpening) {
  const Drawing d = Row({{'a', "hallway_1"}, {'b', "hallway_2"}, {'c', "hallway_3"}});
  const Area area = testing::DrawnArea(d);
  const TopoBuildOptions o;
  topo::Builder b = Graph(area, o);
  ASSERT_EQ(Alive(b), 3) << "a centre line per hallway";
  const size_t before = b.branches().size();
  b.ConnectRegions();
  EXPECT_TRUE(b.branchless().empty());
  // Two openings (a-b, b-c), each joined by a new branch through its middle.
  ASSERT_EQ(b.branches().size(), before + 2);
  for (size_t i = before; i < b.branches().size(); ++i) {
    const topo::Branch& j = b.branches()[i];
    const double mid_col = j.path[j.path.size() / 2].col;
    EXPECT_TRUE(std::abs(mid_col - 13 * d.cell_px) < 8 || std::abs(mid_col - 26 * d.cell_px) < 8)
        << "through an opening, at column " << mid_col;
  }
  // Simplified: the chain of degree-2 vertices becomes one branch from end to end.
  b.Simplify();
  ASSERT_EQ(Alive(b), 1);
  for (const topo::Branch& br : b.branches()) {
    if (!br.alive) continue;
    // Thinning leaves each end about the half-width (0.7 m, 14 pixels) short of its wall, the
    // walls' faces being at pixel columns 4 and 159.
    EXPECT_LE(std::min(br.path.front().col, br.path.back().col), 4 + 15);
    EXPECT_GE(std::max(br.path.front().col, br.path.back().col), 159 - 15);
    EXPECT_GT(br.length(), 6.0);
  }
}

TEST(TopoRegions, AnOpenSpaceIsCrossedStraightBetweenItsOpenings) {
  const Drawing d = Row({{'a', "hallway_1"}, {'b', "openspace_1"}, {'c', "hallway_2"}});
  const Area area = testing::DrawnArea(d);
  const TopoBuildOptions o;
  topo::Builder b = Graph(area, o);
  const Pixel inside = CellCentre(d, 4, 20);
  EXPECT_FALSE(b.skeleton().at(inside.row, inside.col)) << "no thinned centre line in a hub";
  EXPECT_EQ(Alive(b), 2);
  const size_t before = b.branches().size();
  b.ConnectRegions();
  // Each opening joins its hallway's centre line to a vertex at the opening; between the two
  // openings, one straight branch.
  ASSERT_EQ(b.branches().size(), before + 3);
  const topo::Branch& cross = b.branches().back();
  for (const Pixel& p : cross.path) {
    EXPECT_NEAR(p.row, cross.path.front().row, 1) << "straight along the row";
  }
  EXPECT_NEAR(cross.length(), 2.6, 0.3) << "from one opening to the other";
}

TEST(TopoRegions, ALobbyWithNoCentreLineIsAHub) {
  // A square lobby (2.6 x 2.6 m) between two hallways thins to a point, not a branch.
  Drawing d;
  d.rows.push_back(std::string(41, '#'));
  for (int i = 0; i < 13; ++i) {
    const bool hall = i >= 3 && i < 10;
    d.rows.push_back("#" + std::string(13, hall ? 'a' : '#') + std::string(13, 'b') +
                     std::string(13, hall ? 'c' : '#') + "#");
  }
  d.rows.push_back(std::string(41, '#'));
  d.rooms = {{'a', "hallway_1"}, {'b', "lobby_1"}, {'c', "hallway_2"}};
  const Area area = testing::DrawnArea(d);
  const TopoBuildOptions o;
  topo::Builder b = Graph(area, o);
  b.ConnectRegions();
  const int lobby = area.rooms[1].name == "lobby_1" ? 1 : -1;
  ASSERT_EQ(lobby, 1);
  EXPECT_EQ(b.branchless(), std::set<int>{lobby});
  EXPECT_TRUE(b.IsHub(lobby));
  b.Simplify();
  EXPECT_EQ(Alive(b), 1) << "the two hallways, joined across the lobby, are one corridor";
}

}  // namespace
}  // namespace gnbench
