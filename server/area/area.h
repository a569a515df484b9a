#pragma once
// An office area of 2D-3D-S as the benchmark sees it: metric layers, rooms and topological map.
#include <Eigen/Core>
#include <string>
#include <unordered_map>
#include <vector>

#include "server/area/grid.h"
#include "server/area/topo_map.h"

namespace gnbench {

// A planar robot pose in world coordinates (metres, radians, yaw counter-clockwise from +x).
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

// The robot-height obstacle map (the png, ROS map_server semantics).
enum class Cell : uint8_t { kFree = 0, kOccupied = 1, kUnknown = 2 };

struct Pixel {
  int row = 0;
  int col = 0;
  bool operator==(const Pixel&) const = default;
};

struct Room {
  int id = 0;          // value in semantic_map
  std::string name;    // "office_4"
  std::string prefix;  // "office"
  PlaceCategory category = PlaceCategory::kRoom;
  bool enclosed = false;                 // office, conferenceRoom, copyRoom, pantry, WC
  bool invalid = false;                  // listed in the yaml's invalid_rooms
  Pixel bbox_min;                        // 0-based, inclusive (the .mat's upper_left_px - 1)
  Pixel bbox_max;                        // 0-based, inclusive (the .mat's lower_right_px - 1)
  int cells = 0;                         // cells of semantic_map with this id
  std::vector<Eigen::Vector2d> polygon;  // outer boundary in world coordinates, counter-clockwise
  int node = -1;                         // its room node in the TopoMap, -1 when none
};

struct MapYaml {
  std::string image;
  double resolution = 0.0;
  double origin_x = 0.0;
  double origin_y = 0.0;
  double origin_yaw = 0.0;
  int negate = 0;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  std::string mat_file;
  std::string graph_file;
};

class Area {
 public:
  std::string name;  // "area_3": the yaml's file stem
  std::string yaml_path;
  MapYaml meta;
  int rows = 0;
  int cols = 0;

  Grid<uint8_t> png;      // the occupancy image as read
  Grid<Cell> obstacles;   // png under the yaml thresholds
  Grid<uint8_t> walls;    // .mat occupancy_grid == 0
  Grid<uint8_t> clutter;  // .mat clutter_grid == 1 (seen from above, any height)
  Grid<int> semantic;     // .mat semantic_map, room id per cell, 0 = none
  Grid<float> clearance;  // metres from each cell centre to the nearest non-free png cell

  std::vector<Room> rooms;
  std::vector<std::string> invalid_rooms;
  TopoMap topo;
  std::vector<std::string> warnings;  // tolerated oddities (e.g. node_sizes for no node)

  double resolution() const { return meta.resolution; }
  double width_m() const { return cols * meta.resolution; }
  double height_m() const { return rows * meta.resolution; }

  // x = col * res + origin.x, y = (H - 1 - row) * res + origin.y (maps README).
  Eigen::Vector2d PixelToWorld(double row, double col) const;
  // The inverse, rounded to the nearest pixel; may lie outside the image.
  Pixel WorldToPixel(const Eigen::Vector2d& world) const;
  bool InImage(const Pixel& p) const {
    return p.row >= 0 && p.col >= 0 && p.row < rows && p.col < cols;
  }

  // The room whose semantic_map cell holds `world`, nullptr outside every room or the image.
  const Room* RoomAt(const Eigen::Vector2d& world) const;
  const Room* FindRoom(const std::string& name) const;
  const Room* RoomById(int id) const;
  // Distance in metres to the nearest occupied or unknown png cell (0 on one, or outside).
  double ClearanceAt(const Eigen::Vector2d& world) const;
  Cell CellAt(const Eigen::Vector2d& world) const;

  // Rebuilds the name/id indices of `rooms` (called by the loader).
  void IndexRooms();

 private:
  std::unordered_map<int, int> room_by_id_;
  std::unordered_map<std::string, int> room_by_name_;
};

// Euclidean distance transform: for every cell, the distance (in cells) from its centre to the
// nearest cell where `obstacle` is true; cells beyond the border count as obstacles.
Grid<float> DistanceTransform(const Grid<uint8_t>& obstacle);

// The outer boundary of the cells of `mask` equal to `value`, as a closed pixel-corner polygon
// (row, col of corners), traced around the largest connected part; collinear corners dropped.
std::vector<Eigen::Vector2d> TraceOuterBoundary(const Grid<int>& mask, int value);

}  // namespace gnbench
