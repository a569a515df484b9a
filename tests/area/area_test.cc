// The area model on the four shared 2D-3D-S areas and on the demo area.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <set>

#include "server/area/bundle.h"
#include "server/area/tasks.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {
using testing::SharedTasks;
using testing::SharedYaml;

// Counts read from the graph json independently of the importer.
struct JsonCounts {
  size_t ovals = 0, lines = 0;
  std::map<std::string, int> labels;
};

JsonCounts CountJson(const std::string& graph_path) {
  std::ifstream in(graph_path);
  const auto j = nlohmann::json::parse(in);
  JsonCounts c;
  c.ovals = j["oval"].size();
  c.lines = j["line"].size();
  std::set<std::string> edge_tags;
  for (const auto& l : j["line"]) edge_tags.insert(l[4]["tags"].get<std::string>());
  for (const auto& t : j["text"]) {
    if (edge_tags.count(t[2]["tags"].get<std::string>()))
      ++c.labels[t[2]["text"].get<std::string>()];
  }
  return c;
}

class SharedArea : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    GNBENCH_REQUIRE_SHARED_MAPS();
    area_ = LoadArea(SharedYaml(GetParam()));
  }
  Area area_;
};

TEST_P(SharedArea, CountsEqualTheFiles) {
  const std::map<std::string, std::pair<size_t, size_t>> readme = {{"area_1", {179, 304}},
                                                                   {"area_3", {81, 127}},
                                                                   {"area_5b", {190, 312}},
                                                                   {"area_6", {202, 355}}};
  const JsonCounts c = CountJson((testing::SharedMapsDir() / area_.meta.graph_file).string());
  EXPECT_EQ(area_.topo.nodes.size(), c.ovals);
  EXPECT_EQ(area_.topo.edges.size(), c.lines);
  EXPECT_EQ(area_.topo.nodes.size(), readme.at(GetParam()).first);
  EXPECT_EQ(area_.topo.edges.size(), readme.at(GetParam()).second);
  // Every label maps to a behaviour, and the per-behaviour counts add up label by label.
  std::map<Behavior, int> expected;
  for (const auto& [label, n] : c.labels) {
    const auto b = ParseBehavior(label);
    ASSERT_TRUE(b.has_value()) << label;
    expected[*b] += n;
  }
  for (Behavior b : kAllBehaviors)
    EXPECT_EQ(area_.topo.CountBehavior(b), expected[b]) << BehaviorName(b);
  EXPECT_EQ(area_.rows, area_.walls.rows);
  EXPECT_EQ(area_.cols, area_.semantic.cols);
  EXPECT_DOUBLE_EQ(area_.resolution(), 0.05);
}

TEST_P(SharedArea, NodesLieInFreeSpaceWithClearance) {
  double min_clearance = 1e9;
  for (const Node& n : area_.topo.nodes) {
    const Pixel p = area_.WorldToPixel(n.world);
    ASSERT_TRUE(area_.InImage(p)) << n.name;
    EXPECT_EQ(area_.obstacles.at(p.row, p.col), Cell::kFree) << n.name;
    min_clearance = std::min(min_clearance, area_.ClearanceAt(n.world));
  }
  // maps README: every node at least 0.11 m from the nearest occupied or unknown cell.
  EXPECT_GE(min_clearance, 0.11 - 1e-6);
  std::printf("%s: smallest node clearance %.3f m\n", GetParam().c_str(), min_clearance);
}

TEST_P(SharedArea, TaskStartsLieInFreeSpaceWithClearance) {
  const auto tasks = LoadAuthorTasks(SharedTasks(GetParam()));
  ASSERT_EQ(tasks.size(), 100u);
  double min_clearance = 1e9;
  for (const AuthorTask& t : tasks) {
    ASSERT_TRUE(area_.InImage(t.start_px)) << t.index;
    EXPECT_EQ(area_.obstacles.at(t.start_px.row, t.start_px.col), Cell::kFree) << t.index;
    min_clearance =
        std::min<double>(min_clearance, area_.clearance.at(t.start_px.row, t.start_px.col));
  }
  EXPECT_GE(min_clearance, 0.2 - 1e-6);
  std::printf("%s: smallest task-start clearance %.3f m\n", GetParam().c_str(), min_clearance);
}

TEST_P(SharedArea, PixelWorldRoundTrips) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> row(0, area_.rows - 1), col(0, area_.cols - 1);
  for (int i = 0; i < 2000; ++i) {
    const Pixel p{row(rng), col(rng)};
    EXPECT_EQ(area_.WorldToPixel(area_.PixelToWorld(p.row, p.col)), p);
  }
  // The README's formula, checked on the corners.
  const auto bl = area_.PixelToWorld(area_.rows - 1, 0);
  EXPECT_NEAR(bl.x(), area_.meta.origin_x, 1e-12);
  EXPECT_NEAR(bl.y(), area_.meta.origin_y, 1e-12);
  const auto tr = area_.PixelToWorld(0, area_.cols - 1);
  EXPECT_NEAR(tr.x(), area_.meta.origin_x + (area_.cols - 1) * 0.05, 1e-9);
  EXPECT_NEAR(tr.y(), area_.meta.origin_y + (area_.rows - 1) * 0.05, 1e-9);
  for (const Node& n : area_.topo.nodes) {
    const Pixel p = area_.WorldToPixel(n.world);
    EXPECT_LE(std::abs(p.col - n.pixel.x()), 0.5 + 1e-9) << n.name;
    EXPECT_LE(std::abs(p.row - n.pixel.y()), 0.5 + 1e-9) << n.name;
  }
}

TEST_P(SharedArea, RoomNodesLieInTheirRooms) {
  int room_nodes = 0;
  for (const Node& n : area_.topo.nodes) {
    if (n.kind != NodeKind::kRoom) continue;
    ++room_nodes;
    const Room* r = area_.RoomAt(n.world);
    ASSERT_NE(r, nullptr) << n.name;
    EXPECT_EQ(r->name, n.name);
    EXPECT_EQ(area_.FindRoom(n.name)->node, n.index);
  }
  EXPECT_GT(room_nodes, 10);
}

TEST_P(SharedArea, RoomsHaveCategoriesBoxesAndPolygons) {
  for (const Room& r : area_.rooms) {
    EXPECT_GT(r.cells, 0) << r.name;
    EXPECT_EQ(CategoryOfPrefix(r.prefix), r.category);
    ASSERT_GE(r.polygon.size(), 4u) << r.name;
    // Polygon area (shoelace) is at most the room's cells and covers most of them.
    double twice = 0;
    for (size_t i = 0; i < r.polygon.size(); ++i) {
      const auto& a = r.polygon[i];
      const auto& b = r.polygon[(i + 1) % r.polygon.size()];
      twice += a.x() * b.y() - b.x() * a.y();
    }
    const double cell_area = r.cells * 0.05 * 0.05;
    EXPECT_GT(twice, 0) << r.name << " is not counter-clockwise";
    EXPECT_GT(twice / 2, 0.5 * cell_area) << r.name;
    // The box contains every cell of the room.
    for (int row = 0; row < area_.rows; ++row) {
      for (int col = 0; col < area_.cols; ++col) {
        if (area_.semantic.at(row, col) != r.id) continue;
        ASSERT_TRUE(row >= r.bbox_min.row && row <= r.bbox_max.row && col >= r.bbox_min.col &&
                    col <= r.bbox_max.col)
            << r.name << " cell " << row << "," << col;
      }
    }
  }
  for (const auto& name : area_.invalid_rooms) {
    const Room* r = area_.FindRoom(name);
    if (r) {
      EXPECT_TRUE(r->invalid);
    }
  }
}

TEST_P(SharedArea, NodeNamesParseIntoKindsAndRooms) {
  int corridor = 0, paired = 0;
  for (const Node& n : area_.topo.nodes) {
    EXPECT_NE(n.kind, NodeKind::kOther) << n.name;
    if (n.kind == NodeKind::kCorridor) {
      ++corridor;
      const int twin = area_.topo.Partner(n.index);
      if (twin >= 0) {
        ++paired;
        EXPECT_EQ(area_.topo.Partner(twin), n.index) << n.name;
        EXPECT_EQ(area_.topo.nodes[twin].direction, OppositeDirection(n.direction)) << n.name;
      } else {
        std::printf("%s: corridor node %s has no twin in the published map\n", GetParam().c_str(),
                    n.name.c_str());
      }
    }
    if (n.kind == NodeKind::kDoor || n.kind == NodeKind::kRoom) {
      EXPECT_EQ(n.category, PlaceCategory::kRoom) << n.name;
    }
  }
  // Rule 4 of the paper: corridors come in two directed sets. The published maps have a few
  // unpaired nodes (area_3's hallway_1-1u); nearly all are paired.
  EXPECT_GE(paired, 0.95 * corridor);
}

TEST_P(SharedArea, TaskHeadingsFollowTheFirstPlanEdge) {
  // The maps README: start_orientation is the heading of the plan's first edge plus uniform noise
  // of up to 20 degrees. Checks world-frame headings and the task conversion together.
  const auto tasks = LoadAuthorTasks(SharedTasks(GetParam()));
  int within = 0, total = 0;
  for (const AuthorTask& t : tasks) {
    const ConvertedTask c = ConvertAuthorTask(area_, t);
    ASSERT_TRUE(c.error.empty()) << c.error;
    if (!c.plan || c.plan->edges.empty()) continue;
    ++total;
    const double d = WrapAngle(c.start_pose.yaw - area_.topo.edges[c.plan->edges[0]].heading);
    within += std::abs(d) <= 20.5 * std::numbers::pi / 180;
  }
  std::printf("%s: %d of %d task headings within 20 degrees of the first plan edge\n",
              GetParam().c_str(), within, total);
  // Not all: our tie-break may pick another first edge, and some short fd edges are off by
  // 21-27 degrees in the published files. With flipped y or heading conventions it would be ~10%.
  EXPECT_GE(within, 0.8 * total);
}

INSTANTIATE_TEST_SUITE_P(Areas, SharedArea, ::testing::ValuesIn(testing::kSharedAreas));

TEST(DistanceTransform, MatchesBruteForce) {
  std::mt19937 rng(3);
  Grid<uint8_t> obstacle(23, 31, 0);
  for (auto& v : obstacle.data) v = (rng() % 13) == 0;
  const Grid<float> d = DistanceTransform(obstacle);
  for (int r = 0; r < obstacle.rows; ++r) {
    for (int c = 0; c < obstacle.cols; ++c) {
      double best = 1e9;
      for (int rr = -1; rr <= obstacle.rows; ++rr) {
        for (int cc = -1; cc <= obstacle.cols; ++cc) {
          const bool obs = !obstacle.contains(rr, cc) || obstacle.at(rr, cc);
          if (obs) best = std::min(best, std::hypot(rr - r, cc - c));
        }
      }
      ASSERT_NEAR(d.at(r, c), best, 1e-4) << r << "," << c;
    }
  }
}

TEST(TraceOuterBoundary, RectangleWithHole) {
  Grid<int> mask(10, 12, 0);
  for (int r = 2; r < 8; ++r) {
    for (int c = 3; c < 10; ++c) mask.at(r, c) = 5;
  }
  mask.at(4, 5) = 0;  // a hole does not change the outer boundary
  const auto poly = TraceOuterBoundary(mask, 5);
  ASSERT_EQ(poly.size(), 4u);
  std::set<std::pair<int, int>> corners;
  for (const auto& p : poly) corners.insert({static_cast<int>(p.x()), static_cast<int>(p.y())});
  EXPECT_EQ(corners, (std::set<std::pair<int, int>>{{2, 3}, {2, 10}, {8, 3}, {8, 10}}));
}

TEST(NodeNames, ParseThePublishedVariants) {
  struct Case {
    const char* name;
    const char* room;
    NodeKind kind;
    char dir;
    const char* twin;
  };
  const Case cases[] = {
      {"office_4", "office_4", NodeKind::kRoom, 0, ""},
      {"office_4_door", "office_4", NodeKind::kDoor, 0, ""},
      {"office_4_door2", "office_4", NodeKind::kDoor, 0, ""},
      {"office_29_door-l", "office_29", NodeKind::kDoor, 'l', "office_29_door-r"},
      {"hallway_4-1l", "hallway_4", NodeKind::kCorridor, 'l', "hallway_4-1r"},
      {"hallway_6_1u", "hallway_6", NodeKind::kCorridor, 'u',
       "hallway_6_1d"},  // area_1 pairs it with hallway_6-1d
      {"lounge_1_2d", "lounge_1", NodeKind::kCorridor, 'd', "lounge_1_2u"},
      {"office_29u", "office_29", NodeKind::kCorridor, 'u', "office_29d"},
      {"openspace_1-2r", "openspace_1", NodeKind::kCorridor, 'r', "openspace_1-2l"},
      {"mystery", "", NodeKind::kOther, 0, ""},
  };
  for (const Case& c : cases) {
    const NodeNameParts p = ParseNodeName(c.name);
    EXPECT_EQ(p.room, c.room) << c.name;
    EXPECT_EQ(p.kind, c.kind) << c.name;
    EXPECT_EQ(p.direction, c.dir) << c.name;
    EXPECT_EQ(PartnerName(c.name), c.twin) << c.name;
  }
  EXPECT_EQ(ParseNodeName("office_4_door2").door_index, 2);
  EXPECT_EQ(ParseBehavior("s_l"), Behavior::kStraight);
  EXPECT_EQ(ParseBehavior("s_r"), Behavior::kStraight);
  EXPECT_EQ(ParseBehavior("tl"), Behavior::kTurnLeft);
  EXPECT_FALSE(ParseBehavior("straight").has_value());
  EXPECT_FALSE(ParseBehavior("x").has_value());
  EXPECT_EQ(CategoryOfPrefix("lobby"), PlaceCategory::kHallway);
  EXPECT_EQ(CategoryOfPrefix("lounge"), PlaceCategory::kOpenSpace);
  EXPECT_EQ(CategoryOfPrefix("storage"), PlaceCategory::kRoom);
  EXPECT_FALSE(IsEnclosedRoomPrefix("storage"));
  EXPECT_TRUE(IsEnclosedRoomPrefix("WC"));
  EXPECT_FALSE(CategoryOfPrefix("garage").has_value());
}

}  // namespace
}  // namespace gnbench
