#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "server/sim/depth_renderer.h"
#include "server/sim/robot.h"

namespace gnbench {

DepthRenderer::DepthRenderer(std::shared_ptr<const CompiledScene> scene, const CameraSpec& camera)
    : scene_(std::move(scene)), camera_(camera) {
  if (const std::string err = camera.Validate(); !err.empty()) throw std::invalid_argument(err);
}

Eigen::Vector2d DepthRenderer::CameraPosition(const Pose2& robot) const {
  if (!std::isfinite(robot.x) || !std::isfinite(robot.y) || !std::isfinite(robot.yaw)) {
    throw std::invalid_argument("pose: x, y and yaw must be finite numbers");
  }
  const SceneGeometry& g = scene_->geometry();
  const Eigen::Vector2d c(robot.x + RobotSpec::kCameraForward * std::cos(robot.yaw),
                          robot.y + RobotSpec::kCameraForward * std::sin(robot.yaw));
  const int col = static_cast<int>(std::floor((c.x() - g.origin_x) / g.resolution + 0.5));
  const int row =
      g.rows - 1 - static_cast<int>(std::floor((c.y() - g.origin_y) / g.resolution + 0.5));
  std::ostringstream msg;
  if (!g.kind.contains(row, col)) {
    msg << "pose: (" << robot.x << ", " << robot.y << ") puts the camera outside the map of "
        << g.area;
    throw std::invalid_argument(msg.str());
  }
  if (g.kind.at(row, col) != 0) {
    msg << "pose: (" << robot.x << ", " << robot.y << ") puts the camera inside "
        << ObstacleName(static_cast<Obstacle>(g.kind.at(row, col))) << " of " << g.area;
    throw std::invalid_argument(msg.str());
  }
  return c;
}

RayCastRenderer::RayCastRenderer(std::shared_ptr<const CompiledScene> scene,
                                 const CameraSpec& camera)
    : DepthRenderer(std::move(scene), camera) {}

void RayCastRenderer::Render(const Pose2& robot, DepthImage& out) {
  const Eigen::Vector2d cam = CameraPosition(robot);
  const SceneGeometry& g = scene_->geometry();
  const CameraSpec& k = camera_;
  out.Resize(k.width, k.height);
  const double hc = RobotSpec::kCameraHeight;
  const double clip = k.clip;
  const double inf = std::numeric_limits<double>::infinity();
  const double fx = std::cos(robot.yaw), fy = std::sin(robot.yaw);  // forward
  const double rx = fy, ry = -fx;                                   // right
  // Continuous grid coordinates: cell (row, col) covers [col, col+1) x [row, row+1).
  const double gx0 = (cam.x() - g.origin_x) / g.resolution + 0.5;
  const double gy0 = (g.rows - 1) - (cam.y() - g.origin_y) / g.resolution + 0.5;
  for (int u = 0; u < k.width; ++u) {
    const double a = k.ray_right(u);
    // Per unit of z-depth the ray moves (dx, dy) in the world, (dgx, dgy) in grid cells.
    const double dgx = (fx + a * rx) / g.resolution;
    const double dgy = -(fy + a * ry) / g.resolution;
    int col = static_cast<int>(std::floor(gx0)), row = static_cast<int>(std::floor(gy0));
    const int step_c = dgx > 0 ? 1 : -1, step_r = dgy > 0 ? 1 : -1;
    const double delta_c = dgx != 0 ? 1.0 / std::abs(dgx) : inf;
    const double delta_r = dgy != 0 ? 1.0 / std::abs(dgy) : inf;
    double next_c = dgx > 0 ? (col + 1 - gx0) * delta_c : dgx < 0 ? (gx0 - col) * delta_c : inf;
    double next_r = dgy > 0 ? (row + 1 - gy0) * delta_r : dgy < 0 ? (gy0 - row) * delta_r : inf;
    spans_.clear();
    double t_in = 0.0;
    double t_exit = inf;  // where the ray leaves the map (no floor or ceiling beyond)
    for (;;) {
      if (row < 0 || col < 0 || row >= g.rows || col >= g.cols) {
        t_exit = t_in;
        break;
      }
      const double t_out = std::min(next_c, next_r);
      const float h = g.height.at(row, col);
      if (h > 0) {
        spans_.push_back({static_cast<float>(t_in), static_cast<float>(t_out), h});
        if (h >= g.ceiling) break;  // full height: nothing behind it is visible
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
      for (const Span& sp : spans_) {
        if (sp.t_in >= hit) break;
        const double z_in = hc + s * sp.t_in;
        if (z_in <= sp.height) {  // the side face (z_in >= 0: the floor comes after)
          hit = sp.t_in;
          break;
        }
        if (s < 0) {  // above the block, looking down: its top face
          const double t_top = (sp.height - hc) / s;
          if (t_top <= sp.t_out) {
            hit = t_top;
            break;
          }
        }
      }
      out.at(u, v) = static_cast<float>(std::min(hit, clip));
    }
  }
}

}  // namespace gnbench
