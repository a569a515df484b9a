// The builder's repair loop (server/mapcheck/map_repair.h): each fault of map_check_test.cc
// repaired, and area_3 end to end.
#include "server/mapcheck/map_repair.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <set>
#include <string>

#include "server/area/bundle.h"
#include "server/area/topo_builder.h"
#include "server/eval/report.h"
#include "server/expert/expert_agent.h"
#include "server/mapcheck/map_edits.h"
#include "server/mapcheck/map_problem.h"
#include "tests/mapcheck/drawings.h"
#include "tests/support/episodes.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

Area Repaired(const Area& base, const MapRepairResult& r) {
  Area area = base;
  SetGraph(area, r.graph, "repaired");
  return area;
}

TEST(MapRepair, TheStretchWithAStrayStationIsMadeFollowable) {
  const Area area = WithStrayStation(Built(testing::TwoOffices()));
  const MapRepairResult r = RepairMap(area);
  EXPECT_FALSE(r.before.ok());
  const Area fixed = Repaired(area, r);
  for (const MapProblem& p : r.after.problems) ADD_FAILURE() << DescribeProblem(fixed, p);
  ASSERT_FALSE(r.edits.empty());
  // Only the stretch between the stations is edited: the stray nodes or the edges past them.
  for (const std::string& e : r.edits) {
    EXPECT_NE(e.find("hallway_1-"), std::string::npos) << e;
    EXPECT_EQ(e.find("office_"), std::string::npos) << e;
  }
  // The offices' edges are as built.
  const Area built = Built(testing::TwoOffices());
  for (const Edge& e : built.topo.edges) {
    const Node &s = built.topo.nodes[e.source], &t = built.topo.nodes[e.target];
    if (s.kind == NodeKind::kCorridor && t.kind == NodeKind::kCorridor) continue;
    EXPECT_GE(fixed.topo.FindEdge(fixed.topo.FindNode(s.name), fixed.topo.FindNode(t.name)), 0)
        << s.name << " -> " << t.name;
  }
  EXPECT_EQ(GraphProblems(fixed), 0);
  // The same repair on three threads.
  MapRepairOptions three;
  three.check.threads = 3;
  const MapRepairResult again = RepairMap(area, three);
  EXPECT_EQ(again.graph.dump(), r.graph.dump());
  EXPECT_EQ(again.edits, r.edits);
}

TEST(MapRepair, APassingMapIsLeftAsItIs) {
  const Area area = Built(testing::TwoOffices());
  const MapRepairResult r = RepairMap(area);
  EXPECT_TRUE(r.before.ok());
  EXPECT_TRUE(r.edits.empty());
  EXPECT_EQ(r.graph.dump(), GraphJsonOf(area.topo).dump());
}

TEST(MapRepair, TheTwoDoorRoomKeepsOneDoorAndNoPlanPassesThroughIt) {
  const Area area = Built(testing::TwoDoorRoom());
  MapRepairOptions o;
  o.check.check_routes = false;  // the transit repair alone
  o.check.check_edges = false;
  const MapRepairResult r = RepairMap(area, o);
  ASSERT_GT(r.before.Count(ProblemKind::kTransit), 0);
  EXPECT_EQ(r.after.Count(ProblemKind::kTransit), 0);
  EXPECT_EQ(r.after.Count(ProblemKind::kNoPlan), 0) << "every room can still be reached";
  const Area fixed = Repaired(area, r);
  int doors = 0;
  for (const Node& n : fixed.topo.nodes) doors += n.kind == NodeKind::kDoor && n.room == "office_1";
  EXPECT_EQ(doors, 1);
  EXPECT_EQ(fixed.topo.nodes[HomeDoor(fixed, "office_1")].room, "office_1");
  // office_2 to office_3 now goes round by the hallways.
  const auto plan =
      PlanPath(fixed.topo, fixed.topo.FindNode("office_2"), fixed.topo.FindNode("office_3"));
  ASSERT_TRUE(plan);
  for (int n : plan->nodes) EXPECT_NE(fixed.topo.nodes[n].room, "office_1");
  // Unless the user asks for plans through rooms.
  o.allow_transit = true;
  EXPECT_TRUE(RepairMap(area, o).edits.empty());
}

// End to end on area_3 (the validation area): the map built from its png and .mat, repaired, and
// the expert on the authors' 100 tasks planned on it (authors' protocol, fatal contacts): the
// issue's targets, a protocol ceiling within 3 points of the area's own map's and at least 98% of
// success within it.
TEST(MapRepair, Area3BuiltAndRepairedMeetsTheTargets) {
  GNBENCH_REQUIRE_SHARED_MAPS();
  Area area = LoadArea(testing::SharedYaml("area_3"), GraphLoad::kSkip);
  SetGraph(area, BuildTopoMap(area).graph, "built");
  MapRepairOptions options;
  options.check.threads = 2;  // the same report as on one (MapCheck.Area3TheReportIs...)
  const MapRepairResult r = RepairMap(area, options);
  EXPECT_LE(r.after.problems.size(), r.before.problems.size());
  EXPECT_EQ(r.after.Count(ProblemKind::kTransit), 0);
  EXPECT_EQ(r.after.Count(ProblemKind::kNoPlan), 0);
  const Area fixed = Repaired(area, r);
  // The report after the repair is the check of the map written (renumbered in place after the
  // corridor nodes left without edges were dropped).
  const bool dropped = std::any_of(r.edits.begin(), r.edits.end(), [](const std::string& e) {
    return e.find("left without edges") != std::string::npos;
  });
  EXPECT_TRUE(dropped) << "area_3's repair drops nodes left without edges";
  EXPECT_EQ(CheckReportJson(fixed, r.after).dump(),
            CheckReportJson(fixed, CheckMap(fixed, options.check)).dump());
  const Area own = LoadArea(testing::SharedYaml("area_3"));
  auto run = [](const Area& a) {
    const auto scene = CompiledScene::Compile(a);
    const std::vector<NavTask> tasks = AuthorsTasks(a, testing::SharedTasks("area_3"));
    SuiteOptions opt;
    opt.workers = 2;
    opt.episode.contacts = ContactRule::kFatal;
    return Summarize(a, tasks, RunSuite({&a, scene}, tasks, testing::Make<ExpertAgent>(), opt));
  };
  const RunSummary built = run(fixed), reference = run(own);
  std::printf("area_3 repaired: ceiling %d/%d (own map %d/%d), within ceiling %s, %zu edits\n",
              built.ceiling.successes, built.ceiling.attempts, reference.ceiling.successes,
              reference.ceiling.attempts, RateCell(built.success_within_ceiling).c_str(),
              r.edits.size());
  EXPECT_GE(built.ceiling.successes, reference.ceiling.successes - 3);
  ASSERT_GT(built.success_within_ceiling.attempts, 0);
  EXPECT_GE(*built.success_within_ceiling.value(), 0.98);
}

// The strict repairs (--repair strict and passing) keep no edit whose check finds an edge or room
// pair failing that passed before: robust moves the stray pair 1 m east, which leaves fewer
// problems but makes the edge into the moved node fail; strict and passing drop the stretch's edges
// instead.
TEST(MapRepair, TheStrictRepairKeepsNoEditThatBreaksWhatPassed) {
  const Area area = WithStrayStation(Built(testing::TwoOffices()));
  const MapCheckReport report = CheckMap(area);
  ASSERT_FALSE(report.problems.empty());
  auto key = [](const Area& a, const MapProblem& p) {
    const auto& n = a.topo.nodes;
    return std::string(ProblemKindName(p.kind)) + " " +
           (p.kind == ProblemKind::kEdge ? n[p.plan[0]].name + " " + n[p.plan[1]].name
                                         : n[p.start_node].name + " " + n[p.goal_node].name);
  };
  std::set<std::string> before;
  for (const MapProblem& p : report.problems) before.insert(key(area, p));
  auto repaired_once = [&](KeepRule keep, std::string* edit) {
    Area a = area;
    MapCheckReport r = report;
    MapRepairOptions o;
    o.keep = keep;
    EXPECT_TRUE(RepairProblem(a, report.problems.front(), o, r, edit));
    std::vector<std::string> made;  // failures the edit made
    for (const MapProblem& p : CheckMap(a).problems) {
      if (!before.count(key(a, p))) made.push_back(key(a, p));
    }
    return made;
  };
  std::string robust_edit;
  const std::vector<std::string> robust_made = repaired_once(KeepRule::kFewer, &robust_edit);
  EXPECT_NE(robust_edit.find("moved hallway_1-9r"), std::string::npos) << robust_edit;
  EXPECT_EQ(robust_made, std::vector<std::string>{"edge hallway_1-1r hallway_1-9r"});
  for (KeepRule keep : {KeepRule::kNoNewProblem, KeepRule::kNoNewFailure}) {
    std::string edit;
    EXPECT_EQ(repaired_once(keep, &edit), std::vector<std::string>{}) << edit;
    EXPECT_EQ(edit.find("moved"), std::string::npos) << edit;
    // The whole repair makes the stretch followable too, without moving a node.
    MapRepairOptions o;
    o.keep = keep;
    const MapRepairResult r = RepairMap(area, o);
    const Area fixed = Repaired(area, r);
    for (const MapProblem& p : r.after.problems) ADD_FAILURE() << DescribeProblem(fixed, p);
    for (const std::string& e : r.edits) EXPECT_EQ(e.find("moved"), std::string::npos) << e;
  }
}

}  // namespace
}  // namespace gnbench
