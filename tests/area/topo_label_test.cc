// The builder's first stage (topo_label.cc): free space labelled by room, and the doors found
// where a room's cells meet a corridor's.
#include <gtest/gtest.h>

#include <cmath>

#include "server/area/topo_builder_state.h"
#include "tests/area/drawn_area.h"

namespace gnbench {
namespace {

using testing::CellCentre;
using testing::Drawing;

// An office (4 x 2.8 m) above a hallway (1.4 m wide), joined by one or two 1 m doorways of no
// room's cells.
Drawing OfficeOverHallway(int doors = 1) {
  Drawing d;
  const std::string wall(40, '#');
  d.rows.push_back(wall);
  for (int i = 0; i < 14; ++i) d.rows.push_back("#" + std::string(20, 'o') + std::string(19, '#'));
  d.rows.push_back(doors == 1 ? "########.....###########################"
                              : "###.....#####.....######################");
  for (int i = 0; i < 7; ++i) d.rows.push_back("#" + std::string(38, 'h') + "#");
  d.rows.push_back(wall);
  d.rooms = {{'o', "office_1"}, {'h', "hallway_1"}};
  return d;
}

int RoomIndex(const Area& a, const std::string& name) {
  for (size_t i = 0; i < a.rooms.size(); ++i)
    if (a.rooms[i].name == name) return static_cast<int>(i);
  return -1;
}

TEST(TopoLabel, PassableCellsKeepClearOfWallsAndTakeTheirRoom) {
  const Drawing d = OfficeOverHallway();
  const Area area = testing::DrawnArea(d);
  const TopoBuildOptions o;
  topo::Builder b(area, o);
  b.Label();
  const Pixel hall = CellCentre(d, 19, 20), office = CellCentre(d, 7, 7);
  EXPECT_TRUE(b.passable().at(hall.row, hall.col));
  EXPECT_EQ(b.label().at(hall.row, hall.col), RoomIndex(area, "hallway_1"));
  EXPECT_EQ(b.label().at(office.row, office.col), RoomIndex(area, "office_1"));
  // A free cell closer than the clearance (0.2 m) to the hallway's wall is not passable.
  const Pixel edge = {16 * d.cell_px + 1, 20 * d.cell_px};
  EXPECT_GT(area.clearance.at(edge.row, edge.col), 0);
  EXPECT_FALSE(b.passable().at(edge.row, edge.col));
  EXPECT_EQ(b.label().at(edge.row, edge.col), -1);
  // The doorway belongs to no room in the .mat: its free cells take a room's label.
  const Pixel doorway = CellCentre(d, 15, 10);
  EXPECT_TRUE(b.passable().at(doorway.row, doorway.col));
  EXPECT_GE(b.label().at(doorway.row, doorway.col), 0);
}

TEST(TopoLabel, FreeSpaceBeyondLabelReachBelongsToNoRoom) {
  // A hallway whose east end opens onto 3 m of free space outside every room.
  Drawing d;
  d.rows.push_back(std::string(40, '#'));
  for (int i = 0; i < 7; ++i) d.rows.push_back("#" + std::string(24, 'h') + std::string(15, '.'));
  d.rows.push_back(std::string(40, '#'));
  d.rooms = {{'h', "hallway_1"}};
  const Area area = testing::DrawnArea(d);
  const TopoBuildOptions o;  // label_reach 0.6 m: 3 characters
  topo::Builder b(area, o);
  b.Label();
  const Pixel near = CellCentre(d, 4, 26), far = CellCentre(d, 4, 36);
  EXPECT_EQ(b.label().at(near.row, near.col), 0) << "within label_reach of the hallway";
  EXPECT_TRUE(b.passable().at(far.row, far.col));
  EXPECT_EQ(b.label().at(far.row, far.col), -1) << "2.2 m beyond it";
}

TEST(TopoLabel, ADoorPerOpeningFacingIntoItsRoom) {
  for (int doors : {1, 2}) {
    const Drawing d = OfficeOverHallway(doors);
    const Area area = testing::DrawnArea(d);
    const TopoBuildOptions o;
    topo::Builder b(area, o);
    b.Label();
    b.FindDoors();
    ASSERT_EQ(b.doors().size(), static_cast<size_t>(doors));
    for (const topo::Door& door : b.doors()) {
      SCOPED_TRACE("door at column " + std::to_string(door.doorway.col));
      EXPECT_EQ(door.room, RoomIndex(area, "office_1"));
      // The opening is 1 m between the walls' faces; the robot's centre sees it a cell wider.
      EXPECT_NEAR(door.width, 1.0, 0.15);
      EXPECT_NEAR(door.inward, M_PI / 2, 0.1) << "north, into the office";
      // The door node lies inside the office, above the doorway row.
      EXPECT_LT(door.node.x(), 15 * d.cell_px);
      EXPECT_EQ(area.semantic.at(static_cast<int>(door.node.x()), static_cast<int>(door.node.y())),
                area.rooms[door.room].id);
    }
  }
}

}  // namespace
}  // namespace gnbench
