#include "tests/sim/raycast_reference.h"

#include <cmath>
#include <limits>
#include <vector>

#include "server/sim/robot.h"

namespace gnbench::testing {

void ReferenceRayCast(const SceneGeometry& g, const CameraSpec& k, const Pose2& robot,
                      DepthImage& out) {
  struct Span {
    float t_in, t_out, height;
  };
  std::vector<Span> spans;
  const double cx = robot.x + RobotSpec::kCameraForward * std::cos(robot.yaw);
  const double cy = robot.y + RobotSpec::kCameraForward * std::sin(robot.yaw);
  out.Resize(k.width, k.height);
  const double hc = RobotSpec::kCameraHeight, clip = k.clip;
  const double inf = std::numeric_limits<double>::infinity();
  const double fx = std::cos(robot.yaw), fy = std::sin(robot.yaw);
  const double rx = fy, ry = -fx;
  const double gx0 = (cx - g.origin_x) / g.resolution + 0.5;
  const double gy0 = (g.rows - 1) - (cy - g.origin_y) / g.resolution + 0.5;
  for (int u = 0; u < k.width; ++u) {
    const double a = k.ray_right(u);
    const double dgx = (fx + a * rx) / g.resolution, dgy = -(fy + a * ry) / g.resolution;
    int col = static_cast<int>(std::floor(gx0)), row = static_cast<int>(std::floor(gy0));
    const int step_c = dgx > 0 ? 1 : -1, step_r = dgy > 0 ? 1 : -1;
    const double delta_c = dgx != 0 ? 1.0 / std::abs(dgx) : inf;
    const double delta_r = dgy != 0 ? 1.0 / std::abs(dgy) : inf;
    double next_c = dgx > 0 ? (col + 1 - gx0) * delta_c : dgx < 0 ? (gx0 - col) * delta_c : inf;
    double next_r = dgy > 0 ? (row + 1 - gy0) * delta_r : dgy < 0 ? (gy0 - row) * delta_r : inf;
    spans.clear();
    double t_in = 0.0, t_exit = inf;
    for (;;) {
      if (row < 0 || col < 0 || row >= g.rows || col >= g.cols) {
        t_exit = t_in;
        break;
      }
      const double t_out = std::min(next_c, next_r);
      const float h = g.height.at(row, col);
      if (h > 0) {
        spans.push_back({static_cast<float>(t_in), static_cast<float>(t_out), h});
        if (h >= g.ceiling) break;
      }
      if (t_out > clip) break;
      t_in = t_out;
      if (next_c < next_r) {
        next_c += delta_c;
        col += step_c;
      } else {
        next_r += delta_r;
        row += step_r;
      }
    }
    for (int v = 0; v < k.height; ++v) {
      const double s = k.ray_up(v);
      double t_plane = s < 0 ? hc / -s : s > 0 ? (g.ceiling - hc) / s : inf;
      if (t_plane > t_exit) t_plane = inf;
      double hit = t_plane;
      for (const Span& sp : spans) {
        if (sp.t_in >= hit) break;
        if (hc + s * sp.t_in <= sp.height) {
          hit = sp.t_in;
          break;
        }
        if (s < 0 && (sp.height - hc) / s <= sp.t_out) {
          hit = (sp.height - hc) / s;
          break;
        }
      }
      out.at(u, v) = static_cast<float>(std::min(hit, clip));
    }
  }
}

}  // namespace gnbench::testing
