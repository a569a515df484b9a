#pragma once
// The robot and its depth camera, as models/turtlebot.xml builds them: its size, its speed caps
// and its kinematics, defined once for the simulation (Sim::Step), the expert's dry run and the
// behaviour networks' commands.
#include <algorithm>
#include <cmath>
#include <string>

#include "server/area/area.h"

namespace gnbench {

struct RobotSpec {
  // Base radius (plan-view disc). A Kobuki base is 0.176 m; the authors' own task starts lie down
  // to 0.175 m from the nearest obstacle cell (area_5b task 47), so their robot was no wider: 0.17
  // m.
  static constexpr double kRadius = 0.17;
  static constexpr double kHeight = 0.40;           // m
  static constexpr double kMaxLinear = 0.5;         // m/s (the paper's cap)
  static constexpr double kMaxAngular = 1.5;        // rad/s (Turtlebot 2 turns at up to ~3; halved)
  static constexpr double kControlPeriod = 0.2;     // s, 5 Hz
  static constexpr double kPhysicsTimestep = 0.02;  // s, MuJoCo's step (Euler): 10 per period
  static constexpr double kCameraHeight = 0.45;     // m above the floor
  static constexpr double kCameraForward = 0.08;    // m ahead of the base centre
};

// A command in the robot frame: v in m/s forward, w in rad/s counter-clockwise.
struct Command {
  double v = 0.0;
  double w = 0.0;
};

// A command (v, w) held within the speed caps: |v| <= kMaxLinear, |w| <= kMaxAngular.
inline double ClampLinear(double v) {
  return std::clamp(v, -RobotSpec::kMaxLinear, RobotSpec::kMaxLinear);
}
inline double ClampAngular(double w) {
  return std::clamp(w, -RobotSpec::kMaxAngular, RobotSpec::kMaxAngular);
}

// The base's kinematics, a unicycle: under (v, w) at heading yaw the world-frame velocity of the
// planar joints (x, y, yaw) is (v cos yaw, v sin yaw, w). Sim::Step sets MuJoCo's joint
// velocities from it before each physics step; IntegrateFreeSpace integrates it the same way
// (explicit Euler, velocity from the heading at the start of each step) without obstacles.
struct PlanarVelocity {
  double x, y, yaw;
};
inline PlanarVelocity BaseVelocity(double yaw, double v, double w) {
  return {v * std::cos(yaw), v * std::sin(yaw), w};
}
// One control period of a clamped command from `p` in free space: kControlPeriod /
// kPhysicsTimestep Euler steps, as Sim::Step integrates it where nothing is hit (the displacement
// of a step of dt is BaseVelocity(yaw, v dt, w dt)).
inline Pose2 IntegrateFreeSpace(Pose2 p, double v, double w) {
  const double dt = RobotSpec::kPhysicsTimestep;
  v = ClampLinear(v);
  w = ClampAngular(w);
  const int steps = static_cast<int>(std::lround(RobotSpec::kControlPeriod / dt));
  for (int i = 0; i < steps; ++i) {
    const PlanarVelocity d = BaseVelocity(p.yaw, dt * v, dt * w);
    p.x += d.x;
    p.y += d.y;
    p.yaw += d.yaw;
  }
  return p;
}

// The text of models/turtlebot.xml, embedded at build time.
const std::string& TurtlebotMjcf();

}  // namespace gnbench
