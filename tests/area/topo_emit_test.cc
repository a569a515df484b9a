// The builder's last stage (topo_emit.cc): stations along the corridors, and the map written as
// the authors' json, with each edge's behaviour.
#include <gtest/gtest.h>

#include <set>

#include "server/area/topo_builder_state.h"
#include "tests/area/drawn_area.h"

namespace gnbench {
namespace {

using testing::Drawing;

TopoBuildResult Build(const Area& area, const TopoBuildOptions& o, topo::Builder& b) {
  b.Label();
  b.FindDoors();
  b.Skeleton();
  b.BuildGraph();
  b.ConnectRegions();
  b.Simplify();
  b.AttachDoors();
  b.SplitCorners();
  b.PlaceStations();
  return b.Emit();
}

// "source name -> target name: behaviour" of each line of the json.
std::set<std::string> Edges(const nlohmann::json& graph) {
  std::map<std::string, std::string> name;  // node tag -> name
  for (const auto& t : graph["text"]) {
    const std::string tags = t[2]["tags"];
    if (tags.rfind("node_", 0) == 0) name[tags] = t[2]["text"];
  }
  std::set<std::string> out;
  for (const auto& t : graph["text"]) {
    const std::string tags = t[2]["tags"];
    if (tags.rfind("edge_", 0) != 0) continue;
    const size_t s = tags.find(" node_"), e = tags.rfind(" node_");
    out.insert(name[tags.substr(s + 1, e - s - 1)] + " -> " + name[tags.substr(e + 1)] + ": " +
               std::string(t[2]["text"]));
  }
  return out;
}

TEST(TopoEmit, AStationBesideTheDoorAndTheTurnsIntoAndOutOfTheRoom) {
  const Area area = testing::DrawnArea(testing::OfficeAndHallway(false));
  const TopoBuildOptions o;
  topo::Builder b(area, o);
  const TopoBuildResult r = Build(area, o, b);
  // The hallway leads to one door only: it is cut back to the door's transition, which gets one
  // station station_offset (0.9 m) east of it, facing east.
  ASSERT_EQ(b.stations().size(), 1u);
  EXPECT_NEAR(b.stations()[0].t, o.station_offset, 1e-9);
  EXPECT_NEAR(b.stations()[0].heading, 0.0, 0.05);
  EXPECT_EQ(b.stations()[0].region, "hallway_1");
  EXPECT_EQ(r.stats.doors, 1);
  EXPECT_EQ(r.stats.stations, 1);
  EXPECT_EQ(r.stats.rooms_with_node, 1);
  EXPECT_EQ(r.stats.rooms_without_door, std::vector<std::string>{}) << "the hallway is no room";
  // Arriving westward, the office lies to the right; leaving its door southward, east is left.
  EXPECT_EQ(Edges(r.graph),
            (std::set<std::string>{"office_1 -> office_1_door: fd", "hallway_1-1l -> office_1: tr",
                                   "office_1_door -> hallway_1-1r: tl"}));
  EXPECT_EQ(r.graph["oval"].size(), 4u) << "office_1, its door, the station's two nodes";
}

TEST(TopoEmit, BetweenTwoDoorsCorridorFollowBothWays) {
  const Area area = testing::DrawnArea(testing::OfficeAndHallway(true));
  const TopoBuildOptions o;
  topo::Builder b(area, o);
  const TopoBuildResult r = Build(area, o, b);
  EXPECT_EQ(r.stats.doors, 2);
  // Two stations, joined by cf both ways; straight on into the east office at the hallway's end
  // (s), and straight out of it (cf); the turns at the west office's door as before.
  EXPECT_EQ(Edges(r.graph), (std::set<std::string>{
                                "hallway_1-1l -> office_1: tr",
                                "hallway_1-1r -> hallway_1-2r: cf",
                                "hallway_1-2l -> hallway_1-1l: cf",
                                "hallway_1-2r -> office_2: s",
                                "office_1 -> office_1_door: fd",
                                "office_1_door -> hallway_1-1r: tl",
                                "office_2 -> office_2_door: fd",
                                "office_2_door -> hallway_1-2l: cf",
                            }));
  // Stations along the stretch between the doors are no farther apart than station_spacing.
  std::vector<double> ts;
  for (const topo::Station& s : b.stations()) ts.push_back(s.t);
  std::sort(ts.begin(), ts.end());
  for (size_t i = 1; i < ts.size(); ++i) EXPECT_LE(ts[i] - ts[i - 1], o.station_spacing + 1e-9);
}

TEST(TopoEmit, TheJsonIsTheAuthorsFormat) {
  const Area area = testing::DrawnArea(testing::OfficeAndHallway(false));
  const TopoBuildOptions o;
  topo::Builder b(area, o);
  const nlohmann::json g = Build(area, o, b).graph;
  ASSERT_TRUE(g.contains("oval") && g.contains("text") && g.contains("line"));
  // An oval per node, 6 pixels across, red for rooms and doors and blue for corridor nodes.
  for (const auto& oval : g["oval"]) {
    EXPECT_NEAR(double(oval[2]) - double(oval[0]), 6.0, 1e-9);
    const std::string tag = oval[4]["tags"];
    EXPECT_EQ(tag.rfind("node_", 0), 0u);
  }
  // A line per edge with an arrow at its target; its tags name it and its two nodes.
  ASSERT_EQ(g["line"].size(), 3u);
  for (const auto& line : g["line"]) {
    EXPECT_EQ(line[4]["arrow"], "last");
    const std::string tags = line[4]["tags"];
    EXPECT_EQ(std::count(tags.begin(), tags.end(), ' '), 2) << tags;
  }
}

}  // namespace
}  // namespace gnbench
