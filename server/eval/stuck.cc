#include "server/eval/stuck.h"

#include <cmath>

#include "server/area/tasks.h"

namespace gnbench {

bool SummedStuck::Add(double driven, double turned) {
  steps_.emplace_back(driven, turned);
  driven_ += driven;
  turned_ += turned;
  if (static_cast<int>(steps_.size()) > window_) {
    driven_ -= steps_.front().first;
    turned_ -= steps_.front().second;
    steps_.pop_front();
  }
  return static_cast<int>(steps_.size()) == window_ && driven_ < distance_ && turned_ < turn_;
}

float AuthorsStuck::QuaternionZ(double yaw) {
  return static_cast<float>(std::sin(WrapAngle(yaw) / 2));
}

bool AuthorsStuck::Add(const Pose2& pose) {
  poses_.push_back(pose);
  if (static_cast<int>(poses_.size()) > window_) poses_.pop_front();
  if (static_cast<int>(poses_.size()) < window_) return false;
  const Pose2& a = poses_.front();
  // compute_dist of two float32 positions: np.linalg.norm in float32.
  const float dx = static_cast<float>(pose.x) - static_cast<float>(a.x);
  const float dy = static_cast<float>(pose.y) - static_cast<float>(a.y);
  const float d = std::sqrt(dx * dx + dy * dy);
  last_distance_ = d;
  // compute_angle_delta(za, zb) of float32 scalars: zb - za in float32 (never over pi, so never
  // shifted), compared with the threshold in double.
  const float delta = QuaternionZ(pose.yaw) - QuaternionZ(a.yaw);
  return d < distance_ && static_cast<double>(delta) < turn_;
}

}  // namespace gnbench
