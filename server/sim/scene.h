#pragma once
// An area as a MuJoCo scene: the png's occupied cells extruded to walls and furniture, a floor,
// a ceiling and the robot; compiled once per area and shared read-only.
#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

#include "server/area/area.h"
#include "server/sim/camera.h"

namespace gnbench {

enum class Obstacle : uint8_t { kNone = 0, kFurniture = 1, kWall = 2 };
const char* ObstacleName(Obstacle o);

struct SceneOptions {
  // Heights of the extrusion. Cells that are occupied (or unknown) in the png and walls in the
  // .mat rise to the ceiling; other occupied cells are furniture. Unknown png cells are walls:
  // the robot may not enter them and nothing is known to lie behind them.
  double ceiling = 3.0;
  double furniture_height = 0.8;
  // How cells become boxes: greedy maximal rectangles (the default), or one box per horizontal
  // run of cells (the naive scene the benchmark compares against).
  enum class Merge { kRectangles, kRowRuns } merge = Merge::kRectangles;
};

struct ObstacleBox {
  int row0 = 0, col0 = 0, rows = 0, cols = 0;  // cells covered
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;       // world extent, metres
  double height = 0;
  Obstacle kind = Obstacle::kNone;
};

// The extruded geometry, shared by the MuJoCo scene and the fast renderer, so both see one world.
struct SceneGeometry {
  std::string area;
  int rows = 0, cols = 0;
  double resolution = 0, origin_x = 0, origin_y = 0;
  double ceiling = 3.0;
  Grid<uint8_t> kind;  // Obstacle per cell
  Grid<float> height;  // metres per cell, 0 = free
  std::vector<ObstacleBox> boxes;

  // World edges of cell (row, col): cell centres follow the maps README transform.
  double CellX0(int col) const { return origin_x + (col - 0.5) * resolution; }
  double CellY0(int row) const { return origin_y + (rows - 1 - row - 0.5) * resolution; }

  // Indices of the boxes that overlap the world rectangle [x0, x1] x [y0, y1], ascending.
  std::vector<int> BoxesNear(double x0, double y0, double x1, double y1) const;

  // Spatial index: boxes per bucket of `bucket_cells` x `bucket_cells` cells.
  int bucket_cells = 16;
  int bucket_rows = 0, bucket_cols = 0;
  std::vector<std::vector<int>> buckets;
};

SceneGeometry BuildSceneGeometry(const Area& area, const SceneOptions& options = {});

// The MJCF of a scene: floor, ceiling, one box geom per ObstacleBox (named w<i> or f<i>), and
// the robot of models/turtlebot.xml.
std::string SceneMjcf(const SceneGeometry& geometry, const CameraSpec& camera);
// The MJCF of the contact model that Sim steps: the robot and `proxies` box geoms (p0, p1, ...)
// that each worker moves onto the obstacle boxes near its robot.
std::string ContactMjcf(int proxies);

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using ModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;

// Compiles MJCF text (with models/turtlebot.xml available to <include>). Throws with MuJoCo's
// message, prefixed by `what`.
ModelPtr CompileMjcf(const std::string& xml, const std::string& what);

// A compiled scene: the full MuJoCo model of the area (the scene rendered by the reference
// renderer) and the contact model that workers step. Immutable after Compile: workers copy what
// they change (see Sim).
class CompiledScene {
 public:
  static constexpr int kProxies = 64;  // proxy boxes of the shared contact model
  static std::shared_ptr<const CompiledScene> Compile(const Area& area,
                                                      const SceneOptions& options = {},
                                                      const CameraSpec& camera = {});
  const SceneGeometry& geometry() const { return geometry_; }
  const mjModel* model() const { return model_.get(); }
  const mjModel* contact_model() const { return contact_model_.get(); }
  int first_obstacle_geom() const { return first_obstacle_geom_; }  // geoms of boxes[i] = first + i
  int robot_geom() const { return robot_geom_; }
  int camera() const { return camera_; }
  int joint_x() const { return qpos_x_; }  // qpos addresses of the planar joints
  int joint_y() const { return qpos_y_; }
  int joint_yaw() const { return qpos_yaw_; }

 private:
  SceneGeometry geometry_;
  ModelPtr model_;
  ModelPtr contact_model_;
  int first_obstacle_geom_ = 0, robot_geom_ = 0, camera_ = 0;
  int qpos_x_ = 0, qpos_y_ = 0, qpos_yaw_ = 0;
};

}  // namespace gnbench
