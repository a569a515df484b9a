#pragma once
// The depth camera's intrinsics: a pinhole with square pixels, symmetric frustum, level.
#include <cmath>
#include <numbers>
#include <string>

#include "server/common/angles.h"

namespace gnbench {

struct CameraSpec {
  int width = 320;
  int height = 240;
  double hfov_deg = 150.0;  // horizontal field of view (the paper: 150 degrees)
  double clip = 3.5;        // z-depth beyond this reads as `clip` (the paper: 3.5 m)

  static constexpr int kMaxSide = 4096;

  double focal() const { return (width / 2.0) / std::tan(hfov_deg * kPi / 360.0); }
  double fovy_deg() const { return 2.0 * std::atan((height / 2.0) / focal()) * 180.0 / kPi; }
  // Direction of pixel (u, v) centre: right and up offsets per unit of z-depth.
  double ray_right(int u) const { return (u + 0.5 - width / 2.0) / focal(); }
  double ray_up(int v) const { return (height / 2.0 - v - 0.5) / focal(); }

  // Empty when valid, else a message naming the field.
  std::string Validate() const {
    if (width < 1 || width > kMaxSide)
      return "camera width must be in 1.." + std::to_string(kMaxSide) + ", got " +
             std::to_string(width);
    if (height < 1 || height > kMaxSide)
      return "camera height must be in 1.." + std::to_string(kMaxSide) + ", got " +
             std::to_string(height);
    if (!(hfov_deg > 1 && hfov_deg < 179)) return "camera hfov_deg must be in (1, 179)";
    if (!(clip > 0.1 && clip <= 20)) return "camera clip must be in (0.1, 20] m";
    return "";
  }
};

}  // namespace gnbench
