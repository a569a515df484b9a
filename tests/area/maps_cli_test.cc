// gnbench-maps, run as a person would run it.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "server/area/bundle.h"
#include "server/area/image_io.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

std::string Tool() { return (testing::BinaryDir() / "gnbench-maps").string(); }

TEST(MapsCli, InfoOnTheDemo) {
  const auto r = testing::RunCommand(Tool() + " info " + testing::DemoYaml());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("nodes: 34"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("edges: 52 (cf 14, fd 8, tl 12, tr 12, s 6)"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("rooms: 10 (hallway 2, room 8)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("24.00 x 16.00 m"), std::string::npos) << r.output;
}

TEST(MapsCli, InfoAsJson) {
  const auto r = testing::RunCommand(Tool() + " info --json " + testing::DemoYaml());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["name"], "demo");
  EXPECT_EQ(j["topo_map"]["nodes"].size(), 34u);
  EXPECT_EQ(j["topo_map"]["edges"].size(), 52u);
  EXPECT_EQ(j["rooms"].size(), 10u);
  EXPECT_EQ(j["topo_map"]["edges"][0]["source"], j["topo_map"]["nodes"][0]["name"]);
}

TEST(MapsCli, PlanAndItsErrors) {
  auto r = testing::RunCommand(Tool() + " plan " + testing::DemoYaml() + " office_1 WC_1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("plan: 9 nodes, 8 edges"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("-fd-> office_1_door"), std::string::npos) << r.output;
  r = testing::RunCommand(Tool() + " plan " + testing::DemoYaml() + " office_1 office_99");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown node 'office_99'"), std::string::npos) << r.output;
  r = testing::RunCommand(Tool() + " plan no/such/area.yaml a b");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no/such/area.yaml"), std::string::npos) << r.output;
}

TEST(MapsCli, TopoBuildsABundleThatLoadsAndComparesAsJson) {
  testing::TempDir dir;
  const std::string graph = (dir.path() / "demo_graph_auto.json").string();
  const std::string yaml = (dir.path() / "demo.yaml").string();
  auto r = testing::RunCommand(Tool() + " topo " + testing::DemoYaml() + " -o " + graph +
                               " --yaml " + yaml);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The demo's own map has 52 edges: its 6 s edges straight across the corridor are not built.
  // As built, 46; six plans turn round through a room (the corridor has no U-turn), and the repair
  // adds an exit each, the other way out of the door (tl or tr), leaving none.
  EXPECT_NE(r.output.find("check of the built map: 6 problems (edges 0, routes 0, no plan 0, "
                          "transit 6)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("repair: added office_1_door -tl-> hallway_1-2l"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("check after 6 repairs: 0 problems"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("34 nodes, 52 edges (cf 14, fd 8, tl 15, tr 15, s 0)"), std::string::npos)
      << r.output;
  // The written yaml names the demo's png and .mat relative to itself, and the built graph.
  const Area area = LoadArea(yaml);
  EXPECT_EQ(area.topo.nodes.size(), 34u);
  EXPECT_EQ(area.meta.graph_file, "demo_graph_auto.json");
  EXPECT_EQ(area.rows, LoadArea(testing::DemoYaml()).rows);
  const std::string own = (testing::SourceDir() / "maps" / "demo" / "demo_graph_v1.json").string();
  r = testing::RunCommand(
      Tool() + " compare-topo " + testing::DemoYaml() + " " + graph + " " + own + " --json", false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_GE(j["plan_agreement"].get<double>(), 0.9);  // the target
  EXPECT_EQ(j["tasks"], 24);
  EXPECT_EQ(j["nodes"]["door"]["matched"], 8);
  // Bad input names the file.
  r = testing::RunCommand(Tool() + " compare-topo " + testing::DemoYaml() + " no/such.json " + own);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no/such.json: graph: file not found"), std::string::npos) << r.output;
  r = testing::RunCommand(Tool() + " topo " + testing::DemoYaml() + " -o no/such/dir/g.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no/such/dir/g.json: graph: cannot write the file"), std::string::npos)
      << r.output;
}

// --param sets a builder option: stations at most 2 m apart put more of them on the demo's
// corridor (10 pairs of nodes, each with its cf edge), and a bad option or repair mode is refused
// by name.
TEST(MapsCli, TopoTakesBuilderOptions) {
  testing::TempDir dir;
  const std::string graph = (dir.path() / "g.json").string();
  // Without the repair (--repair none), the map as built.
  auto r = testing::RunCommand(Tool() + " topo --param station_spacing=2 " + testing::DemoYaml() +
                               " -o " + graph + " --param door_depth=0.3 --repair none");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("44 nodes, 56 edges (cf 24, fd 8, tl 12, tr 12, s 0)"), std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("check"), std::string::npos) << r.output;
  r = testing::RunCommand(Tool() + " topo " + testing::DemoYaml() + " -o " + graph +
                          " --param station_spacing");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--param station_spacing: give NAME=VALUE"), std::string::npos)
      << r.output;
  r = testing::RunCommand(Tool() + " topo " + testing::DemoYaml() + " -o " + graph +
                          " --param spacing=2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("spacing=2: no builder option 'spacing'"), std::string::npos) << r.output;
  // The repair's modes, and a bad one refused by name.
  r = testing::RunCommand(Tool() + " topo " + testing::DemoYaml() + " -o " + graph +
                          " --repair robustly");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--repair: robustly not in {robust,strict,passing,plain,none}"),
            std::string::npos)
      << r.output;
}

// check: the built and repaired demo map passes (exit 0); the demo's own map does not (exit 1):
// its five s edges straight across the corridor pass a station the robot is annotated on.
TEST(MapsCli, CheckTellsWhetherAMapCanBeFollowed) {
  testing::TempDir dir;
  const std::string yaml = (dir.path() / "demo.yaml").string();
  auto r = testing::RunCommand(Tool() + " topo " + testing::DemoYaml() + " -o " +
                               (dir.path() / "g.json").string() + " --yaml " + yaml);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = testing::RunCommand(Tool() + " check " + yaml, false);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("52 edges, 56 room pairs from 24 starts checked"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("problems: 0 (edges 0, routes 0, no plan 0, transit 0): the map passes"),
            std::string::npos)
      << r.output;
  const std::string pictures = (dir.path() / "pictures").string();
  r = testing::RunCommand(
      Tool() + " check " + testing::DemoYaml() + " --json --pictures " + pictures, false);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_FALSE(j["ok"].get<bool>());
  EXPECT_EQ(j["counts"]["edge"], 5);
  EXPECT_EQ(j["counts"]["route"], 0);
  for (const auto& p : j["problems"]) {
    EXPECT_EQ(p["kind"], "edge");
    EXPECT_EQ(p["plan"].size(), 2u);
    EXPECT_FALSE(p["blockers"].empty()) << p.dump();
  }
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "pictures" / "problem_000_edge.png"));
  // The same report on one thread and on three.
  const auto one =
      testing::RunCommand(Tool() + " check " + testing::DemoYaml() + " --threads 1", false);
  const auto three =
      testing::RunCommand(Tool() + " check " + testing::DemoYaml() + " --threads 3", false);
  EXPECT_EQ(one.exit_code, 1) << one.output;
  EXPECT_EQ(three.output, one.output);
  // Bad input names the file or the flag.
  r = testing::RunCommand(Tool() + " check " + testing::DemoYaml() + " --threads -1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--threads"), std::string::npos) << r.output;
  r = testing::RunCommand(Tool() + " check no/such.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no/such.yaml: yaml: file not found"), std::string::npos) << r.output;
}

TEST(MapsCli, TasksOnTheDemo) {
  const auto r =
      testing::RunCommand(Tool() + " tasks " + testing::DemoYaml() + " " + testing::DemoTasks());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(
      r.output.find("tasks: 24, with a plan: 24 (100.0%), without a plan: 0, not convertible: 0"),
      std::string::npos)
      << r.output;
}

TEST(MapsCli, TasksOnTheSharedAreas) {
  GNBENCH_REQUIRE_SHARED_MAPS();
  for (const auto& a : testing::kSharedAreas) {
    const auto r = testing::RunCommand(Tool() + " tasks " + testing::SharedYaml(a) + " " +
                                       testing::SharedTasks(a));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto line = r.output.substr(r.output.rfind("tasks: "));
    std::printf("%s: %s", a.c_str(), line.c_str());
    EXPECT_NE(line.find("tasks: 100, with a plan: 100 (100.0%)"), std::string::npos) << line;
  }
}

TEST(MapsCli, DrawWritesAPicture) {
  testing::TempDir tmp;
  const std::string out = (tmp.path() / "demo.png").string();
  const auto r = testing::RunCommand(Tool() + " draw " + testing::DemoYaml() + " -o " + out +
                                     " --scale 2 --plan office_1 WC_1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Grid<uint8_t> img = ReadPngGray(out);
  EXPECT_EQ(img.rows, 320 * 2);
  EXPECT_EQ(img.cols, 480 * 2);
  // Not blank: walls (dark) and free space (light) both present.
  int dark = 0, light = 0;
  for (uint8_t v : img.data) {
    if (v < 40) ++dark;
    if (v > 200) ++light;
  }
  EXPECT_GT(dark, 1000);
  EXPECT_GT(light, 1000);
}

}  // namespace
}  // namespace gnbench
