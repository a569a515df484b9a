#pragma once
// The expert's path-following controllers: commands (v, w) within the robot's speed caps that
// drive the robot along a path of points, and turn it in place where the path turns more than the
// robot can while driving. Two laws:
//  - pursuit: steer towards the point `lookahead` ahead along the path, the speed falling linearly
//    to zero as the heading error grows to `pursuit_stop`, turning in place only beyond;
//  - segment tracking: drive along the current segment, turning in place where the heading error
//    exceeds `segment_turn_in_place` (every bend of the path a stop).
#include <Eigen/Core>
#include <vector>

#include "server/area/area.h"
#include "server/common/angles.h"
#include "server/sim/robot.h"

namespace gnbench {

struct PathControllerOptions {
  double lookahead = 0.35;                       // m along the path (pursuit)
  double pursuit_stop = Radians(45.0);           // rad of heading error where v reaches 0
  double pursuit_gain = 2.5;                     // rad/s of w per rad of heading error
  double segment_turn_in_place = Radians(12.0);  // rad of heading error (segment tracking)
  // Segment tracking steers back onto the segment by atan2(offset, segment_return) radians, at
  // most segment_max_return (about 8 degrees).
  double segment_return = 0.25;      // m
  double segment_max_return = 0.14;  // rad
  // A segment counts as passed within this distance of its end.
  double passed_tolerance = 0.01;  // m
};

enum class ControlLaw { kPursuit, kSegments };

class PathController {
 public:
  explicit PathController(const PathControllerOptions& options = {}) : options_(options) {}
  // The path to follow from its first point, the direction the search turned in place at each
  // point (signed heading steps, 0: none; a turn the long way round is kept the long way), and the
  // heading to face at the end.
  void SetPath(std::vector<Eigen::Vector2d> points, std::vector<int> turns, double final_heading);
  void set_law(ControlLaw law) { law_ = law; }
  ControlLaw law() const { return law_; }
  const std::vector<Eigen::Vector2d>& path() const { return path_; }
  // The index of the path point being driven to (the controller's progress); a dry run saves and
  // restores it.
  size_t target() const { return target_; }
  void set_target(size_t t) { target_ = t; }
  // The command for the robot at `pose`; advances the target past the segments the robot has
  // passed. At the end of the path: turn in place to the final heading.
  Command Track(const Pose2& pose);

 private:
  Command Pursue(const Pose2& pose);
  Command FollowSegment(const Pose2& pose);
  // Advances target_ past zero-length segments and those whose end the robot at `pos` has passed
  // or is within passed_tolerance of (measured from the segment's start when the robot is behind
  // it and behind_is_start); false at the end of the path.
  bool NextSegment(const Eigen::Vector2d& pos, bool behind_is_start);
  // An in-place turn by heading error `err`, the way the search turned at this point when that
  // is the long way round.
  Command TurnInPlace(double err) const;

  PathControllerOptions options_;
  ControlLaw law_ = ControlLaw::kSegments;
  std::vector<Eigen::Vector2d> path_;
  std::vector<int> turns_;
  double final_heading_ = 0;
  size_t target_ = 0;
};

}  // namespace gnbench
