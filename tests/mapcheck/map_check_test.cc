// The map check (server/mapcheck/map_check.h) on drawn areas: a built map it passes, and each
// problem it tells, shown by a fault put into that map.
#include "server/mapcheck/map_check.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "server/area/bundle.h"
#include "server/area/planner.h"
#include "server/area/topo_builder.h"
#include "server/mapcheck/map_problem.h"
#include "tests/mapcheck/drawings.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {}  // namespace

Area Built(const testing::Drawing& d) {
  Area area = testing::DrawnArea(d);
  SetGraph(area, BuildTopoMap(area).graph, "built");
  return area;
}

// A stray pair of corridor nodes halfway between the hallway's two stations, joined to both:
// the plans skip it (fewer edges without it), but driving east or west the robot passes it, and
// its edges point the way it goes.
Area WithStrayStation(const Area& built) {
  Area area = built;
  TopoMap& t = area.topo;
  const int r1 = t.FindNode("hallway_1-1r"), r2 = t.FindNode("hallway_1-2r");
  const int l1 = t.FindNode("hallway_1-1l"), l2 = t.FindNode("hallway_1-2l");
  EXPECT_TRUE(r1 >= 0 && r2 >= 0 && l1 >= 0 && l2 >= 0);
  for (const char* name : {"hallway_1-9r", "hallway_1-9l"}) {
    Node n = t.nodes[name[11] == 'r' ? r1 : l1];
    n.name = name;
    n.direction = name[11];
    n.pixel = (t.nodes[r1].pixel + t.nodes[r2].pixel) / 2;
    n.index = static_cast<int>(t.nodes.size());
    t.nodes.push_back(n);
  }
  const int r9 = static_cast<int>(t.nodes.size()) - 2, l9 = r9 + 1;
  for (auto [s, g] : {std::pair{r1, r9}, {r9, r2}, {l2, l9}, {l9, l1}}) {
    Edge e;
    e.source = s;
    e.target = g;
    t.edges.push_back(e);
  }
  SetGraph(area, GraphJsonOf(t), "with a stray station");
  return area;
}

namespace {

TEST(MapCheck, TheBuiltMapOfTwoOfficesPasses) {
  const Area area = Built(testing::TwoOffices());
  const MapCheckReport r = CheckMap(area);
  EXPECT_EQ(r.edges_checked, static_cast<int>(area.topo.edges.size()));
  EXPECT_EQ(r.pairs_checked, 2);
  EXPECT_GE(r.starts, 3) << "the room nodes and points sampled in the rooms";
  for (const MapProblem& p : r.problems) ADD_FAILURE() << DescribeProblem(area, p);
  EXPECT_TRUE(r.ok());
}

TEST(MapCheck, AStrayStationBlocksTheEdgesAndRoutesPastIt) {
  const Area area = WithStrayStation(Built(testing::TwoOffices()));
  const MapCheckReport r = CheckMap(area);
  const int r9 = area.topo.FindNode("hallway_1-9r"), l9 = area.topo.FindNode("hallway_1-9l");
  ASSERT_GT(r.Count(ProblemKind::kRoute), 0);
  ASSERT_GT(r.Count(ProblemKind::kEdge), 0);
  for (const MapProblem& p : r.problems) {
    ASSERT_FALSE(p.blockers.empty()) << DescribeProblem(area, p);
    const int b = p.blockers.front().first;
    EXPECT_TRUE(b == r9 || b == l9) << DescribeProblem(area, p);
    EXPECT_EQ(std::count(p.plan.begin(), p.plan.end(), b), 0) << "a blocker is off the plan";
    EXPECT_EQ(p.reached.front(), p.plan.front()) << "the robot leaves from the plan's start";
  }
  // Told by name, with the picture and the json.
  const std::string line = DescribeProblem(area, r.problems.front());
  EXPECT_NE(line.find("blocked by hallway_1-9"), std::string::npos) << line;
  const RgbImage img = DrawProblem(area, r.problems.front());
  EXPECT_GT(img.rows, 20);
  const nlohmann::json j = CheckReportJson(area, r);
  EXPECT_FALSE(j["ok"].get<bool>());
  EXPECT_EQ(j["counts"]["route"].get<int>(), r.Count(ProblemKind::kRoute));
}

TEST(MapCheck, ARoomNoEdgeEntersHasNoPlan) {
  Area area = Built(testing::TwoOffices());
  const int office_2 = area.topo.FindNode("office_2");
  auto& edges = area.topo.edges;
  edges.erase(std::remove_if(edges.begin(), edges.end(),
                             [&](const Edge& e) { return e.target == office_2; }),
              edges.end());
  SetGraph(area, GraphJsonOf(area.topo), "no way into office_2");
  MapCheckOptions o;
  o.check_routes = false;
  const MapCheckReport r = CheckMap(area, o);
  ASSERT_EQ(r.Count(ProblemKind::kNoPlan), 1);
  const MapProblem& p = r.problems.back();
  EXPECT_EQ(area.topo.nodes[p.start_node].name, "office_1");
  EXPECT_EQ(area.topo.nodes[p.goal_node].name, "office_2");
}

TEST(MapCheck, APlanThroughATwoDoorRoomIsATransit) {
  const Area area = Built(testing::TwoDoorRoom());
  MapCheckOptions o;
  o.check_routes = false;
  o.check_edges = false;
  const MapCheckReport r = CheckMap(area, o);
  bool found = false;
  for (const MapProblem& p : r.problems) {
    ASSERT_EQ(p.kind, ProblemKind::kTransit) << DescribeProblem(area, p);
    EXPECT_EQ(p.through, std::vector<std::string>{"office_1"}) << DescribeProblem(area, p);
    found |= area.topo.nodes[p.start_node].name == "office_2" &&
             area.topo.nodes[p.goal_node].name == "office_3";
  }
  std::string names, plan_text;
  for (const Node& n : area.topo.nodes) names += n.name + " ";
  if (const auto plan =
          PlanPath(area.topo, area.topo.FindNode("office_2"), area.topo.FindNode("office_3")))
    for (int n : plan->nodes) plan_text += area.topo.nodes[n].name + " ";
  EXPECT_TRUE(found) << "office_2 -> office_3 goes through office_1: " << names << " | "
                     << plan_text;
  EXPECT_EQ(
      TransitRooms(area, {area.topo.FindNode("office_1"), area.topo.FindNode("office_1_door")}),
      std::vector<std::string>{})
      << "a plan's own start room is no transit";
}

// The check's threads and its stop count on real data: area_3's built map (38 problems).
TEST(MapCheck, Area3TheReportIsTheSameOnAnyNumberOfThreads) {
  GNBENCH_REQUIRE_SHARED_MAPS();
  Area area = LoadArea(testing::SharedYaml("area_3"), GraphLoad::kSkip);
  SetGraph(area, BuildTopoMap(area).graph, "built");
  const MapCheckReport one = CheckMap(area);
  ASSERT_GT(one.problems.size(), 10u);
  const std::string text = CheckReportJson(area, one).dump();
  MapCheckOptions o;
  o.threads = 3;
  const MapCheckReport three = CheckMap(area, o);
  EXPECT_TRUE(three.complete);
  EXPECT_EQ(CheckReportJson(area, three).dump(), text);
  // Searching some items first leaves the complete report as it is.
  o.first = [&](int u, int v) { return u == one.problems.back().start_node && v >= 0; };
  EXPECT_EQ(CheckReportJson(area, CheckMap(area, o)).dump(), text);
  // A stop count: the check ends at that many problems and says so; one more than there are
  // lets it finish with the same report.
  for (int threads : {1, 2}) {
    o.threads = threads;
    o.stop_at = 5;
    const MapCheckReport stopped = CheckMap(area, o);
    EXPECT_FALSE(stopped.complete);
    EXPECT_GE(stopped.problems.size(), 5u);
    EXPECT_LT(stopped.problems.size(), one.problems.size());
    o.stop_at = static_cast<int>(one.problems.size()) + 1;
    const MapCheckReport all = CheckMap(area, o);
    EXPECT_TRUE(all.complete);
    EXPECT_EQ(CheckReportJson(area, all).dump(), text);
  }
}

}  // namespace
}  // namespace gnbench
