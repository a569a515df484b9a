#pragma once
// When a robot is stuck: gnbench's rule and the authors'. Each takes the episode's poses (or
// steps) one at a time and says when the episode ends as stuck (docs/evaluation.md, "Protocols").
#include <deque>
#include <utility>

#include "server/area/area.h"

namespace gnbench {

// gnbench's rule: over the last `window` steps less than `distance` metres driven and less than
// `turn` radians turned, each summed step by step. A robot that dithers or spins is not stuck.
class SummedStuck {
 public:
  SummedStuck(int window, double distance, double turn)
      : window_(window), distance_(distance), turn_(turn) {}
  // Adds a step (metres driven, radians turned); true when the robot is stuck.
  bool Add(double driven, double turned);
  double driven() const { return driven_; }

 private:
  int window_;
  double distance_, turn_;
  std::deque<std::pair<double, double>> steps_;
  double driven_ = 0, turned_ = 0;
};

// The authors' rule (NavigationBrain.is_stuck): once `window` poses are held, the first and the
// last of the `window` most recent are less than `distance` apart (float32 positions, as their
// odometry holds them) and compute_angle_delta(a, b) < `turn`, where a and b are element 2 of the
// poses' float32 ROS orientation quaternions (x, y, z, w), which the code takes for the yaw: for
// a planar rotation by yaw it is sin(yaw / 2), and the delta is signed (b - a). So a net turn that
// lowers it counts as no turn.
class AuthorsStuck {
 public:
  AuthorsStuck(int window, double distance, double turn)
      : window_(window), distance_(distance), turn_(turn) {}
  // Adds a pose; true when the robot is stuck.
  bool Add(const Pose2& pose);
  // The distance between the first and the last pose of the window at the last Add.
  double distance() const { return last_distance_; }
  // Element 2 of the float32 ROS quaternion of a planar pose facing `yaw`: the canonical one
  // (w >= 0) of the yaw brought into (-pi, pi], as odometry publishes it.
  static float QuaternionZ(double yaw);

 private:
  int window_;
  double distance_, turn_;
  std::deque<Pose2> poses_;
  double last_distance_ = 0;
};

}  // namespace gnbench
