#pragma once
// The robot and its depth camera, as models/turtlebot.xml builds them.
#include <string>

namespace gnbench {

struct RobotSpec {
  // Base radius (plan-view disc). A Kobuki base is 0.176 m; the authors' own task starts lie down to
  // 0.175 m from the nearest obstacle cell (area_5b task 47), so their robot was no wider: 0.17 m.
  static constexpr double kRadius = 0.17;
  static constexpr double kHeight = 0.40;          // m
  static constexpr double kMaxLinear = 0.5;        // m/s (the paper's cap)
  static constexpr double kMaxAngular = 1.5;       // rad/s (Turtlebot 2 turns at up to ~3; halved)
  static constexpr double kControlPeriod = 0.2;    // s, 5 Hz
  static constexpr double kCameraHeight = 0.45;    // m above the floor
  static constexpr double kCameraForward = 0.08;   // m ahead of the base centre
};

// The text of models/turtlebot.xml, embedded at build time.
const std::string& TurtlebotMjcf();

}  // namespace gnbench
