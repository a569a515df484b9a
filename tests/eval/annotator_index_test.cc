// The annotator's bucket index against the rule it speeds up: outside rooms, the nearest node
// (distance / size) with an edge within the heading tolerance, the first in map order on a tie,
// found by scanning every node. Both room rules, seeded poses anywhere on the map, every area.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "server/area/bundle.h"
#include "server/eval/annotator.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

// The rule as first written: every node in map order.
int ScanAll(const NodeAnnotator& an, const Eigen::Vector2d& p, double yaw) {
  const Area& area = an.area();
  const bool authors = an.rule() == RoomRule::kNamePrefix;
  const float res = static_cast<float>(area.meta.resolution);
  int best = NodeAnnotator::kNone;
  double best_d = std::numeric_limits<double>::infinity();
  for (const Node& n : area.topo.nodes) {
    Eigen::Vector2d at = n.world;
    if (authors) {
      const float col = static_cast<float>(n.pixel.x());
      const float up = static_cast<float>((area.rows - 1) - n.pixel.y());
      at = {static_cast<double>(col * res) + area.meta.origin_x,
            static_cast<double>(up * res) + area.meta.origin_y};
    }
    if (!an.HeadingMatches(n.index, yaw)) continue;
    const double d = (at - p).norm() / n.size;
    if (d < best_d) {
      best_d = d;
      best = n.index;
    }
  }
  return best;
}

// Poses outside rooms where both agree, and the poses compared.
std::pair<int, int> Agreement(const Area& area, RoomRule rule, int poses, unsigned seed) {
  const NodeAnnotator an(area, rule);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(area.meta.origin_x - 0.2,
                                           area.meta.origin_x + area.width_m() + 0.2);
  std::uniform_real_distribution<double> y(area.meta.origin_y - 0.2,
                                           area.meta.origin_y + area.height_m() + 0.2);
  std::uniform_real_distribution<double> yaw(-7.0, 7.0);
  int agree = 0, compared = 0;
  const bool authors = rule == RoomRule::kNamePrefix;
  for (int i = 0; i < poses; ++i) {
    const Pose2 pose{x(rng), y(rng), yaw(rng)};
    const Eigen::Vector2d p =
        authors ? Eigen::Vector2d(static_cast<float>(pose.x), static_cast<float>(pose.y))
                : Eigen::Vector2d(pose.x, pose.y);
    const Room* room = authors ? an.AuthorsRoomAt(pose.x, pose.y) : area.RoomAt(p);
    if (!room || (authors ? InRoomByName(room->name) : room->enclosed)) continue;
    ++compared;
    const double y_used = authors ? NodeAnnotator::AuthorsYaw(pose.yaw) : pose.yaw;
    agree += an.Annotate(pose) == ScanAll(an, p, y_used);
  }
  return {agree, compared};
}

void CheckArea(const Area& area) {
  for (RoomRule rule : {RoomRule::kExactRoom, RoomRule::kNamePrefix}) {
    const auto [agree, compared] = Agreement(area, rule, 20000, 5);
    EXPECT_GT(compared, 500) << area.name;
    EXPECT_EQ(agree, compared) << area.name << " rule " << static_cast<int>(rule);
  }
}

TEST(AnnotatorIndex, DemoOutsideRoomsIsTheScanOfEveryNode) {
  CheckArea(LoadArea(testing::DemoYaml()));
}

TEST(AnnotatorIndex, SharedAreasOutsideRoomsAreTheScanOfEveryNode) {
  GNBENCH_REQUIRE_SHARED_MAPS();
  for (const char* name : {"area_1", "area_3", "area_5b", "area_6"})
    CheckArea(LoadArea(testing::SharedYaml(name)));
}

}  // namespace
}  // namespace gnbench
