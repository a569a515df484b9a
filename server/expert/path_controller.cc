#include "server/expert/path_controller.h"

#include <algorithm>
#include <cmath>

#include "server/area/tasks.h"
#include "server/common/angles.h"
#include "server/sim/robot.h"

namespace gnbench {

void PathController::SetPath(std::vector<Eigen::Vector2d> points, std::vector<int> turns,
                             double final_heading) {
  path_ = std::move(points);
  turns_ = std::move(turns);
  final_heading_ = final_heading;
  target_ = 1;
}

Command PathController::Track(const Pose2& pose) {
  return law_ == ControlLaw::kPursuit ? Pursue(pose) : FollowSegment(pose);
}

bool PathController::NextSegment(const Eigen::Vector2d& pos, bool behind_is_start) {
  for (; target_ < path_.size(); ++target_) {
    const Eigen::Vector2d s0 = path_[target_ - 1], s1 = path_[target_];
    const double len = (s1 - s0).norm();
    if (len < 1e-9) continue;
    const double along = (pos - s0).dot((s1 - s0) / len);
    if (len - (behind_is_start ? std::max(0.0, along) : along) >= options_.passed_tolerance) {
      return true;
    }
  }
  return false;
}

Command PathController::TurnInPlace(double err) const {
  const int hint = turns_[target_ - 1];
  if (hint != 0 && (err > 0) != (hint > 0) && std::abs(err) > kPi / 2) {
    err += hint > 0 ? 2 * kPi : -2 * kPi;
  }
  return {0.0, ClampAngular(err / RobotSpec::kControlPeriod)};
}

Command PathController::Pursue(const Pose2& p) {
  const Eigen::Vector2d pos(p.x, p.y);
  const double T = RobotSpec::kControlPeriod;
  if (!NextSegment(pos, true)) {  // at the end: face the final heading
    return {0.0, ClampAngular(WrapAngle(final_heading_ - p.yaw) / T)};
  }
  const double along = std::max(
      0.0, (pos - path_[target_ - 1]).dot((path_[target_] - path_[target_ - 1]).normalized()));
  // The point `lookahead` along the path from the robot's projection on the current segment, and
  // the path length left to the end.
  Eigen::Vector2d look = path_.back();
  double left = 0;
  {
    const Eigen::Vector2d s0 = path_[target_ - 1], s1 = path_[target_];
    const Eigen::Vector2d u = (s1 - s0).normalized();
    Eigen::Vector2d from = s0 + u * along;
    double need = options_.lookahead;
    bool found = false;
    for (size_t i = target_; i < path_.size(); ++i) {
      const double d = (path_[i] - from).norm();
      if (!found && d >= need) {
        look = from + (path_[i] - from) * (need / d);
        found = true;
      }
      if (!found) need -= d;
      left += d;
      from = path_[i];
    }
  }
  const Eigen::Vector2d to = look - pos;
  const double err = to.norm() < 1e-6 ? WrapAngle(final_heading_ - p.yaw)
                                      : WrapAngle(std::atan2(to.y(), to.x()) - p.yaw);
  if (std::abs(err) > options_.pursuit_stop) return TurnInPlace(err);
  return {std::min(RobotSpec::kMaxLinear * (1.0 - std::abs(err) / options_.pursuit_stop), left / T),
          ClampAngular(options_.pursuit_gain * err)};
}

Command PathController::FollowSegment(const Pose2& p) {
  const Eigen::Vector2d pos(p.x, p.y);
  const double T = RobotSpec::kControlPeriod;
  // Segment following: path_[target_ - 1] -> path_[target_].
  if (!NextSegment(pos, false)) {  // at the end: face the final heading
    return {0.0, ClampAngular(WrapAngle(final_heading_ - p.yaw) / T)};
  }
  const Eigen::Vector2d s0 = path_[target_ - 1], s1 = path_[target_];
  const Eigen::Vector2d u = (s1 - s0).normalized();
  const double remaining = (s1 - s0).norm() - (pos - s0).dot(u);
  const double cross = u.x() * (pos - s0).y() - u.y() * (pos - s0).x();  // > 0: left of it
  const double seg_heading = std::atan2(u.y(), u.x());
  // Steer back onto the segment.
  const double desired =
      seg_heading - std::clamp(std::atan2(cross, options_.segment_return),
                               -options_.segment_max_return, options_.segment_max_return);
  const double err = WrapAngle(desired - p.yaw);
  // Turn the way the search turned at this point (it may have gone the long way round to keep
  // the plan).
  if (std::abs(err) > options_.segment_turn_in_place) return TurnInPlace(err);
  // Drive no further this period than the end of the straight run ahead (segments within the
  // in-place turning threshold of this one), so that turns happen where the path turns.
  double reach = remaining;
  for (size_t i = target_ + 1; i < path_.size() && reach < RobotSpec::kMaxLinear * T; ++i) {
    const Eigen::Vector2d d = path_[i] - path_[i - 1];
    if (d.norm() < 1e-9) continue;
    if (std::abs(WrapAngle(std::atan2(d.y(), d.x()) - seg_heading)) >
        options_.segment_turn_in_place) {
      break;
    }
    reach += d.norm();
  }
  return {std::min(RobotSpec::kMaxLinear, reach / T), ClampAngular(err / T)};
}

}  // namespace gnbench
