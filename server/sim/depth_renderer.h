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
  struct Span {
    float t_in, t_out, height;
  };
  std::vector<Span> spans_;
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
