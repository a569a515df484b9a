// The path controllers on hand-made paths, driven on the robot's kinematics (IntegrateFreeSpace):
// pursuit follows a straight path and a bend without stopping, segment tracking stops at the bend,
// commands stay within the speed caps, and an in-place turn goes the way the search turned.
#include "server/expert/path_controller.h"

#include <gtest/gtest.h>

#include <cmath>

#include "server/area/tasks.h"
#include "server/sim/robot.h"

namespace gnbench {
namespace {

struct Drive {
  Pose2 end;
  int steps = 0, stops = 0;  // periods, and periods turning in place along the path
};

// Drives until the controller gives (0, 0) or 400 periods.
Drive DriveAlong(PathController& c, Pose2 p) {
  Drive d;
  for (; d.steps < 400; ++d.steps) {
    const Command cmd = c.Track(p);
    EXPECT_LE(std::abs(cmd.v), RobotSpec::kMaxLinear);
    EXPECT_LE(std::abs(cmd.w), RobotSpec::kMaxAngular);
    if (std::abs(cmd.v) < 1e-12 && std::abs(cmd.w) < 1e-6) break;
    // Turns in place along the path (the one at its end, to the final heading, is not a stop).
    if (cmd.v == 0 && cmd.w != 0 && c.target() < c.path().size()) ++d.stops;
    p = IntegrateFreeSpace(p, cmd.v, cmd.w);
  }
  d.end = p;
  return d;
}

// An L: 2 m east, then 2 m north, in 0.1 m steps.
std::vector<Eigen::Vector2d> LPath() {
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i <= 20; ++i) p.push_back({0.1 * i, 0.0});
  for (int i = 1; i <= 20; ++i) p.push_back({2.0, 0.1 * i});
  return p;
}

TEST(PathController, PursuitFollowsABendWithoutStopping) {
  PathController c;
  const std::vector<Eigen::Vector2d> path = LPath();
  c.SetPath(path, std::vector<int>(path.size(), 0), M_PI / 2);
  c.set_law(ControlLaw::kPursuit);
  const Drive d = DriveAlong(c, {0, 0, 0});
  EXPECT_LT(std::hypot(d.end.x - 2.0, d.end.y - 2.0), 0.05);
  EXPECT_LT(std::abs(WrapAngle(d.end.yaw - M_PI / 2)), 0.05);
  EXPECT_EQ(d.stops, 0);
  EXPECT_LT(d.steps, 60);  // 4 m at up to 0.5 m/s: 40 periods and the bend
}

TEST(PathController, SegmentTrackingStopsAtTheBend) {
  PathController c;
  const std::vector<Eigen::Vector2d> path = LPath();
  c.SetPath(path, std::vector<int>(path.size(), 0), M_PI / 2);
  c.set_law(ControlLaw::kSegments);
  const Drive d = DriveAlong(c, {0, 0, 0});
  EXPECT_LT(std::hypot(d.end.x - 2.0, d.end.y - 2.0), 0.05);
  EXPECT_GE(d.stops, 1);  // 90 degrees at the corner, turned in place
}

TEST(PathController, AnInPlaceTurnGoesTheWayTheSearchTurned) {
  // The path leads west of a robot facing east: the short way round is either way (pi); the
  // search's hint at the first point says which.
  const std::vector<Eigen::Vector2d> path = {{0, 0}, {-0.1, 0}, {-0.2, 0}, {-1.0, 0}};
  for (int hint : {4, -4}) {
    PathController c;
    std::vector<int> turns(path.size(), 0);
    turns[0] = hint;
    c.SetPath(path, turns, M_PI);
    c.set_law(ControlLaw::kPursuit);
    const Command first = c.Track({0, 0, 0.01});  // just left of east: the short way is left
    EXPECT_EQ(first.v, 0.0);
    EXPECT_EQ(first.w > 0, hint > 0) << "hint " << hint;
  }
}

TEST(PathController, AtTheEndItFacesTheFinalHeading) {
  PathController c;
  c.SetPath({{0, 0}, {0.5, 0}}, {0, 0}, M_PI / 2);
  c.set_law(ControlLaw::kPursuit);
  const Command at_end = c.Track({0.5, 0, 0});
  EXPECT_EQ(at_end.v, 0.0);
  EXPECT_DOUBLE_EQ(at_end.w, RobotSpec::kMaxAngular);  // pi/2 in 0.2 s is beyond the cap
  EXPECT_EQ(c.target(), 2u);
}

}  // namespace
}  // namespace gnbench
