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
    : DepthRenderer(std::move(scene), camera) {
  const double hc = RobotSpec::kCameraHeight;
  const double ceiling = scene_->geometry().ceiling;
  const double inf = std::numeric_limits<double>::infinity();
  for (int v = 0; v < camera_.height; ++v) {
    const double s = camera_.ray_up(v);
    s_.push_back(s);
    t_plane_.push_back(s < 0 ? hc / -s : s > 0 ? (ceiling - hc) / s : inf);
    if (s >= 0) horizon_ = v;
  }
  columns_.resize(static_cast<size_t>(kTile) * camera_.height);
}

int RayCastRenderer::TopRow(float height) {
  for (size_t i = 0; i < heights_.size(); ++i) {
    if (heights_[i] == height) return static_cast<int>(i);
  }
  if (static_cast<int>(heights_.size()) >= kMaxHeights) return -1;
  heights_.push_back(height);
  for (double s : s_) top_.push_back((height - RobotSpec::kCameraHeight) / s);
  return static_cast<int>(heights_.size()) - 1;
}

double RayCastRenderer::MarchColumn(int u, double gx0, double gy0, double fx, double fy, int j) {
  const SceneGeometry& g = scene_->geometry();
  const double inf = std::numeric_limits<double>::infinity();
  const double rx = fy, ry = -fx;  // right
  const double a = camera_.ray_right(u);
  // Per unit of z-depth the ray moves (dx, dy) in the world, (dgx, dgy) in grid cells.
  const double dgx = (fx + a * rx) / g.resolution;
  const double dgy = -(fy + a * ry) / g.resolution;
  int col = static_cast<int>(std::floor(gx0)), row = static_cast<int>(std::floor(gy0));
  const int step_c = dgx > 0 ? 1 : -1, step_r = dgy > 0 ? 1 : -1;
  const double delta_c = dgx != 0 ? 1.0 / std::abs(dgx) : inf;
  const double delta_r = dgy != 0 ? 1.0 / std::abs(dgy) : inf;
  double next_c = dgx > 0 ? (col + 1 - gx0) * delta_c : dgx < 0 ? (gx0 - col) * delta_c : inf;
  double next_r = dgy > 0 ? (row + 1 - gy0) * delta_r : dgy < 0 ? (gy0 - row) * delta_r : inf;
  std::vector<Span>& spans = spans_[j];
  spans.clear();
  double t_in = 0.0;
  for (;;) {
    if (row < 0 || col < 0 || row >= g.rows || col >= g.cols) return t_in;  // no floor beyond
    const double t_out = std::min(next_c, next_r);
    const float h = g.height.at(row, col);
    if (h > 0) {
      spans.push_back({static_cast<float>(t_in), static_cast<float>(t_out), h, TopRow(h)});
      if (h >= g.ceiling) break;  // full height: nothing behind it is visible
    }
    if (t_out > camera_.clip) break;
    t_in = t_out;
    // One cell across or down, without a branch (the choice is unpredictable; x + 0.0 is x for
    // these positive distances).
    const bool across = next_c < next_r;
    next_c += across ? delta_c : 0.0;
    next_r += across ? 0.0 : delta_r;
    col += across ? step_c : 0;
    row += across ? 0 : step_r;
  }
  return inf;
}

void RayCastRenderer::ColumnDepths(int j, float* column) const {
  const double hc = RobotSpec::kCameraHeight, clip = camera_.clip;
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Span>& spans = spans_[j];
  const size_t n = spans.size();
  const int rows = static_cast<int>(s_.size());
  // Looking up or level (s >= 0), from the horizon out: a span is hit at its side face where it
  // starts before the ceiling (or the map's end) and the ray passes under its top. Both tests only
  // fail further out (larger s), so the first span that passes them only moves back.
  size_t p = 0;
  for (int v = horizon_; v >= 0; --v) {
    const double s = s_[v];
    const double plane = t_plane_[v] > t_exit_[j] ? inf : t_plane_[v];
    while (p < n && !(spans[p].t_in < plane && hc + s * spans[p].t_in <= spans[p].height)) ++p;
    column[v] =
        static_cast<float>(std::min(p < n ? static_cast<double>(spans[p].t_in) : plane, clip));
  }
  // Looking down, from the bottom row up: the first span before the floor whose side face or top
  // face the ray meets. The spans that start before the floor are a prefix [0, q) that only grows
  // going up; a span's faces, once missed, stay missed going up, so the search resumes at r.
  size_t r = 0, q = 0;
  for (int v = rows - 1; v > horizon_; --v) {
    const double s = s_[v];
    const double plane = t_plane_[v] > t_exit_[j] ? inf : t_plane_[v];
    while (q < n && spans[q].t_in < plane) ++q;
    double hit = plane;
    for (; r < q; ++r) {
      const Span& sp = spans[r];
      if (hc + s * sp.t_in <= sp.height) {  // the side face
        hit = sp.t_in;
        break;
      }
      const double t_top =
          sp.top >= 0 ? top_[static_cast<size_t>(sp.top) * rows + v] : (sp.height - hc) / s;
      if (t_top <= sp.t_out) {  // above the block: its top face
        hit = t_top;
        break;
      }
    }
    column[v] = static_cast<float>(std::min(hit, clip));
  }
}

void RayCastRenderer::Render(const Pose2& robot, DepthImage& out) {
  const Eigen::Vector2d cam = CameraPosition(robot);
  const SceneGeometry& g = scene_->geometry();
  const CameraSpec& k = camera_;
  // Every pixel is written below: keep the buffer when it has the size already.
  if (out.width != k.width || out.height != k.height ||
      out.depth.size() != static_cast<size_t>(k.width) * k.height) {
    out.Resize(k.width, k.height);
  }
  const double fx = std::cos(robot.yaw), fy = std::sin(robot.yaw);  // forward
  // Continuous grid coordinates: cell (row, col) covers [col, col+1) x [row, row+1).
  const double gx0 = (cam.x() - g.origin_x) / g.resolution + 0.5;
  const double gy0 = (g.rows - 1) - (cam.y() - g.origin_y) / g.resolution + 0.5;
  for (int u0 = 0; u0 < k.width; u0 += kTile) {
    const int n = std::min(kTile, k.width - u0);
    for (int j = 0; j < n; ++j) t_exit_[j] = MarchColumn(u0 + j, gx0, gy0, fx, fy, j);
    for (int j = 0; j < n; ++j) ColumnDepths(j, &columns_[static_cast<size_t>(j) * k.height]);
    for (int v = 0; v < k.height; ++v) {
      float* row = out.depth.data() + static_cast<size_t>(v) * k.width + u0;
      for (int j = 0; j < n; ++j) row[j] = columns_[static_cast<size_t>(j) * k.height + v];
    }
  }
}

}  // namespace gnbench
