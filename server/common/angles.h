#pragma once
// Angles, written once: pi, degrees to radians, and an angle brought into (-pi, pi].
#include <numbers>

namespace gnbench {

inline constexpr double kPi = std::numbers::pi;
// `degrees` in radians (degrees * pi / 180, in that order, as every constant of the project
// was written before).
constexpr double Radians(double degrees) { return degrees * kPi / 180.0; }
// `a` brought into (-pi, pi].
double WrapAngle(double a);

}  // namespace gnbench
