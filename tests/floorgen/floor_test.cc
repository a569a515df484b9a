// Procedural floors (server/floorgen/floor.h): every floor loads, obeys the paper's rules, has
// its tasks, is the same bytes for the same seed, the layouts all occur, its statistics lie within
// the shared areas', and the expert succeeds on at least 95% of the generated tasks (the issue's
// target), run through gnbench-eval as a user runs it.
#include "server/floorgen/floor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "server/area/bundle.h"
#include "server/area/planner.h"
#include "server/area/tasks.h"
#include "tests/support/test_support.h"
#include "tests/support/topo_rules.h"

namespace gnbench {
namespace {
namespace fs = std::filesystem;

std::string Bytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(Floor, LoadsObeysTheRulesAndHasItsTasks) {
  testing::TempDir dir;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    SCOPED_TRACE(seed);
    const FloorResult r = MakeFloor(seed, dir.path().string());
    EXPECT_EQ(r.name, "floor_" + std::to_string(seed));
    const Area area = LoadArea(r.yaml_path);
    EXPECT_TRUE(area.warnings.empty());
    testing::ExpectRoomEntryAndExitRules(area.topo);
    int rooms = 0;
    for (const Room& room : area.rooms) {
      if (room.category != PlaceCategory::kRoom) continue;
      ++rooms;
      // 1-3: each room its node, inside it, with fd to each of its door nodes.
      ASSERT_GE(room.node, 0) << room.name;
      EXPECT_EQ(area.RoomAt(area.topo.nodes[room.node].world), &room) << room.name;
      int doors = 0;
      for (int e : area.topo.out_edges[room.node]) {
        doors += area.topo.edges[e].behavior == Behavior::kFindDoor;
      }
      EXPECT_GE(doors, 1) << room.name;
    }
    EXPECT_EQ(rooms, r.rooms);
    EXPECT_GE(rooms, 4);
    // 4: corridor nodes in twins.
    for (const Node& n : area.topo.nodes) {
      if (n.kind == NodeKind::kCorridor) {
        EXPECT_GE(area.topo.Partner(n.index), 0) << n.name;
      }
    }
    const auto tasks = LoadAuthorTasks((dir.path() / (r.name + "_tasks.json")).string());
    EXPECT_EQ(static_cast<int>(tasks.size()), r.tasks);
    EXPECT_EQ(r.tasks, 20);
    for (const AuthorTask& t : tasks) {
      const ConvertedTask c = ConvertAuthorTask(area, t);
      EXPECT_TRUE(c.plan.has_value()) << t.start_room << " -> " << t.end_room;
      const Room* start = area.RoomAt(Eigen::Vector2d(c.start_pose.x, c.start_pose.y));
      ASSERT_NE(start, nullptr);
      EXPECT_EQ(start->name, t.start_room);
    }
  }
}

// Every room of every floor reaches every other, so a floor has as many tasks as asked for, even
// one (a procgen split's floors: floors times tasks episodes). Seeds 1-60 hold every layout, six
// lobbies among them: a lobby that thinned to no centre line once cut its corridors apart, and a
// short room drawn at a corridor's start once left floor 166 without rooms (checked too).
TEST(Floor, EveryRoomReachesEveryOtherAndEveryTaskIsWritten) {
  testing::TempDir dir;
  std::vector<uint64_t> seeds;
  for (uint64_t seed = 1; seed <= 60; ++seed) seeds.push_back(seed);
  seeds.push_back(166);
  std::map<std::string, int> layouts;
  for (uint64_t seed : seeds) {
    SCOPED_TRACE(seed);
    const FloorResult r = MakeFloor(seed, dir.path().string(), {.tasks = 1, .name = ""});
    ++layouts[FloorLayoutName(r.layout)];
    EXPECT_EQ(r.tasks, 1);
    EXPECT_GE(r.rooms, 4);
    const Area area = LoadArea(r.yaml_path);
    std::vector<const Room*> rooms;
    for (const Room& room : area.rooms) {
      if (room.category == PlaceCategory::kRoom && room.node >= 0) rooms.push_back(&room);
    }
    EXPECT_EQ(static_cast<int>(rooms.size()), r.rooms);
    int missing = 0;
    for (const Room* a : rooms) {
      for (const Room* b : rooms) {
        if (a != b && !PlanPath(area.topo, a->node, b->node)) ++missing;
      }
    }
    EXPECT_EQ(missing, 0) << "room pairs without a plan, of " << rooms.size() * (rooms.size() - 1);
  }
  EXPECT_GE(layouts["lobby"], 5);
  EXPECT_EQ(layouts.size(), 6u);
}

TEST(Floor, TheSameSeedGivesTheSameBytes) {
  testing::TempDir a, b;
  MakeFloor(7, a.path().string());
  MakeFloor(7, b.path().string());
  MakeFloor(8, b.path().string());
  for (const char* suffix : {".yaml", ".png", ".mat", "_graph_auto.json", "_tasks.json"}) {
    const std::string file = std::string("floor_7") + suffix;
    EXPECT_EQ(Bytes(a.path() / file), Bytes(b.path() / file)) << file;
    EXPECT_FALSE(Bytes(a.path() / file).empty()) << file;
  }
  EXPECT_NE(Bytes(b.path() / "floor_7.png"), Bytes(b.path() / "floor_8.png"));
}

// A generator's floors keep the builder options of its day (docs/floors.md, "Versions"): floor
// 428 is one of the three of generator 2's floors 1-1,000 whose graph the builder's defaults of
// 2026-12-23 (exit_back_angle 120) would change.
TEST(Floor, GraphsAreBuiltWithTheGeneratorsOptions) {
  testing::TempDir dir;
  MakeFloor(428, dir.path().string(), {.tasks = 0, .name = ""});
  const Area layers = LoadArea((dir.path() / "floor_428.yaml").string(), GraphLoad::kSkip);
  const std::string written = Bytes(dir.path() / "floor_428_graph_auto.json");
  EXPECT_EQ(written, BuildTopoMap(layers, FloorTopoOptions()).graph.dump() + "\n");
  EXPECT_NE(written, BuildTopoMap(layers).graph.dump() + "\n");
}

TEST(Floor, EveryLayoutOccurs) {
  testing::TempDir dir;
  std::set<std::string> layouts;
  for (uint64_t seed = 1; seed <= 40 && layouts.size() < 6; ++seed) {
    layouts.insert(
        FloorLayoutName(MakeFloor(seed, dir.path().string(), {.tasks = 0, .name = ""}).layout));
  }
  EXPECT_EQ(layouts, (std::set<std::string>{"straight", "L", "T", "loop", "open space", "lobby"}));
}

TEST(Floor, TheExpertSucceedsOnItsTasks) {
  testing::TempDir dir;
  const std::string tool = (testing::BinaryDir() / "gnbench-make-floor").string();
  auto r = testing::RunCommand(tool + " --seeds 1-10 --out " + dir.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  int tasks = 0, successes = 0;
  for (int seed = 1; seed <= 10; ++seed) {
    const std::string name = "floor_" + std::to_string(seed);
    const fs::path out = dir.path() / ("eval_" + name);
    r = testing::RunCommand((testing::BinaryDir() / "gnbench-eval").string() + " --maps " +
                            dir.path().string() + " --area " + name + " --agent expert --tasks " +
                            (dir.path() / (name + "_tasks.json")).string() +
                            " --workers 2 --no-pictures --out " + out.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::ifstream f(out / "report.json");
    const auto report = nlohmann::json::parse(f);
    const int n = report["summary"]["episodes"].get<int>();
    tasks += n;
    successes += static_cast<int>(std::lround(report["summary"]["success_rate"].get<double>() * n));
  }
  EXPECT_GE(tasks, 150);
  EXPECT_GE(successes, 0.95 * tasks) << successes << " of " << tasks;
}

TEST(Floor, StatsOfTheDemoArea) {
  const FloorStats s = MeasureFloor(LoadArea(testing::DemoYaml(), GraphLoad::kSkip));
  EXPECT_EQ(s.rooms, 8);
  EXPECT_EQ(s.doors, 8);
  EXPECT_NEAR(s.door_width_median_m, 1.0, 0.15);
  EXPECT_GT(s.room_furniture, 0.0);
  EXPECT_GT(s.overhead_clutter, 0.0);
  EXPECT_NEAR(s.corridor_width_m, 2.0, 0.4);
}

double MedianOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
}

// The "as the real areas do": for room size and count, corridor width, door width and the
// densities of furniture and clutter, the median over floors 1-30 lies within the range of the
// shared areas (every area_*.yaml there, measured the same way). Floor size and the corridors'
// share are not claimed (docs/floors.md, "Measured").
TEST(Floor, TheirStatisticsLieWithinTheSharedAreas) {
  GNBENCH_REQUIRE_SHARED_MAPS();
  std::vector<FloorStats> real, floors;
  for (const auto& e : fs::directory_iterator(testing::SharedMapsDir())) {
    const std::string n = e.path().filename().string();
    if (n.rfind("area_", 0) == 0 && e.path().extension() == ".yaml")
      real.push_back(MeasureFloor(LoadArea(e.path().string(), GraphLoad::kSkip)));
  }
  ASSERT_GE(real.size(), 2u);
  testing::TempDir dir;
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    const FloorResult r = MakeFloor(seed, dir.path().string(), FloorOptions{1, ""});
    floors.push_back(MeasureFloor(LoadArea(r.yaml_path, GraphLoad::kSkip)));
  }
  const std::vector<std::pair<std::string, double FloorStats::*>> stats = {
      {"room_area_median_m2", &FloorStats::room_area_median_m2},
      {"corridor_width_m", &FloorStats::corridor_width_m},
      {"door_width_median_m", &FloorStats::door_width_median_m},
      {"room_furniture", &FloorStats::room_furniture},
      {"corridor_furniture", &FloorStats::corridor_furniture},
      {"overhead_clutter", &FloorStats::overhead_clutter}};
  auto range_check = [&](const std::string& name, const std::vector<double>& of_real,
                         const std::vector<double>& of_floors) {
    const double lo = *std::min_element(of_real.begin(), of_real.end());
    const double hi = *std::max_element(of_real.begin(), of_real.end());
    const double m = MedianOf(of_floors);
    EXPECT_GE(m, lo) << name << ": the floors' median " << m << ", the areas' " << lo << "-" << hi;
    EXPECT_LE(m, hi) << name << ": the floors' median " << m << ", the areas' " << lo << "-" << hi;
  };
  for (const auto& [name, field] : stats) {
    std::vector<double> a, f;
    for (const FloorStats& s : real) a.push_back(s.*field);
    for (const FloorStats& s : floors) f.push_back(s.*field);
    range_check(name, a, f);
  }
  std::vector<double> a, f;
  for (const FloorStats& s : real) a.push_back(s.rooms);
  for (const FloorStats& s : floors) f.push_back(s.rooms);
  range_check("rooms", a, f);
}

TEST(FloorCli, BadInputIsNamed) {
  const std::string tool = (testing::BinaryDir() / "gnbench-make-floor").string();
  auto r = testing::RunCommand(tool + " --seeds 5-2 --out /tmp/x");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--seeds: '5-2' is not A-B with A <= B"), std::string::npos) << r.output;
  r = testing::RunCommand(tool + " --seed 3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--out: required"), std::string::npos) << r.output;
  r = testing::RunCommand(tool + " stats no/such.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no/such.yaml"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace gnbench
