#pragma once
// Depth images of the robot's camera. Two implementations see the same extruded geometry:
// RayCastRenderer (the fast path, the default for episodes) and OsmesaRenderer (MuJoCo's own
// renderer in an OSMesa context, the reference the fast path is checked against).
#include <memory>

#include "server/area/area.h"
#include "server/sim/camera.h"
#include "server/sim/depth_image.h"
#include "server/sim/scene.h"

namespace gnbench {

class DepthRenderer {
 public:
  virtual ~DepthRenderer() = default;
  // Renders the camera of a robot at `robot` into `out` (resized to the camera). Throws
  // std::invalid_argument when the pose is not finite, lies outside the map, or puts the camera
  // inside an obstacle.
  virtual void Render(const Pose2& robot, DepthImage& out) = 0;
  const CameraSpec& camera() const { return camera_; }

 protected:
  DepthRenderer(std::shared_ptr<const CompiledScene> scene, const CameraSpec& camera);
  // World position of the camera of a robot at `robot`; checks the pose as Render documents.
  Eigen::Vector2d CameraPosition(const Pose2& robot) const;
  std::shared_ptr<const CompiledScene> scene_;
  CameraSpec camera_;
};

// Exact 2.5-D ray casting over the height grid: one ray per image column walks the cells
// (Amanatides-Woo) out to the clip distance and lists the obstacle cells it crosses; each pixel
// of the column then takes the first side face or top face its ray meets, else the floor or the
// ceiling. Stateless apart from scratch buffers: one per thread.
class RayCastRenderer : public DepthRenderer {
 public:
  RayCastRenderer(std::shared_ptr<const CompiledScene> scene, const CameraSpec& camera = {});
  void Render(const Pose2& robot, DepthImage& out) override;

 private:
  // An obstacle cell a column's ray crosses: where it enters and leaves (z-depth) and the row of
  // top_ of its height.
  struct Span {
    float t_in, t_out, height;
    int top;
  };
  // Columns are marched in tiles of this many, then written row by row (contiguous stores).
  static constexpr int kTile = 16;
  // Walks column u's ray over the grid into spans_[j]; returns where it leaves the map (inf when
  // it does not within the clip distance).
  double MarchColumn(int u, double gx0, double gy0, double fx, double fy, int j);
  // The depths of tile column j, top to bottom, into `column` (camera height values).
  void ColumnDepths(int j, float* column) const;
  // The row of top_ of a cell height, added when new (at most kMaxHeights; -1 beyond).
  int TopRow(float height);
  static constexpr int kMaxHeights = 64;

  // Per pixel row, computed once: the ray's rise per unit of z-depth, and where it meets the floor
  // or the ceiling.
  std::vector<double> s_, t_plane_;
  int horizon_ = -1;  // the last row looking up or level (s_ >= 0)
  // Per distinct cell height h met so far: (h - camera height) / s_[v] for each row v (the top
  // face's depth, looking down), in the arithmetic of the per-pixel formula.
  std::vector<float> heights_;
  std::vector<double> top_;
  std::vector<Span> spans_[kTile];
  double t_exit_[kTile] = {};
  std::vector<float> columns_;  // a tile's depths, column by column
};

// MuJoCo's mjr_render of the compiled model into an OSMesa context owned by this object (no
// display, no GPU). The context is made current on the calling thread at each Render: use one
// renderer per thread.
class OsmesaRenderer : public DepthRenderer {
 public:
  // `multisample`: MuJoCo's default 4x offscreen multisampling (the naive path); off for the
  // reference, so each pixel holds the depth at its centre.
  OsmesaRenderer(std::shared_ptr<const CompiledScene> scene, const CameraSpec& camera = {},
                 bool multisample = false);
  ~OsmesaRenderer() override;
  void Render(const Pose2& robot, DepthImage& out) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gnbench
