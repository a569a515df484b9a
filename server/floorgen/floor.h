#pragma once
// Procedural office floors in the upstream bundle format (yaml, png, .mat, graph json, tasks
// json): corridors in one of several layouts, rooms of the real areas' kinds along them with doors
// onto them, furniture and clutter, the topological map built from the layers
// (server/area/topo_builder.h) and room-to-room tasks in the authors' format. The same seed gives
// the same files, byte for byte (the .mat's header time aside). docs/floors.md.
#include <cstdint>
#include <string>
#include <vector>

#include "server/area/area.h"
#include "server/area/topo_builder.h"

namespace gnbench {

// The generator's version: raised whenever a seed's floor changes (docs/floors.md, "Versions"),
// so that floors written by an older generator are known for what they are and written anew.
inline constexpr int kFloorGenerator = 2;

// The builder's options this generator's graphs are built with: the defaults of its day, so that a
// later change to the builder's defaults leaves its floors as they were (docs/floors.md,
// "Versions"). Generator 2: exit_back_angle 180 (no exit edge is dropped).
TopoBuildOptions FloorTopoOptions();

// Layouts the floors are drawn from.
enum class FloorLayout { kStraight, kL, kT, kLoop, kOpenSpace, kLobby };
const char* FloorLayoutName(FloorLayout l);

struct FloorOptions {
  int tasks = 20;    // room-to-room tasks written to the tasks json
  std::string name;  // the area's name and the files' stem; "" gives "floor_<seed>"
};

struct FloorResult {
  std::string name;       // "floor_7"
  std::string yaml_path;  // DIR/floor_7.yaml
  FloorLayout layout = FloorLayout::kStraight;
  int rooms = 0;  // rooms of the room category
  int tasks = 0;
};

// Writes NAME.yaml, .png, .mat, _graph_auto.json and _tasks.json into `out_dir` (made when
// missing), NAME being options.name or floor_<seed>; the floor itself depends on the seed alone.
// Throws std::runtime_error naming the file on a write failure.
FloorResult MakeFloor(uint64_t seed, const std::string& out_dir, const FloorOptions& options = {});

// What a floor looks like in numbers, for comparing generated floors with real areas.
struct FloorStats {
  std::string area;
  double floor_area_m2 = 0;  // cells of any room or corridor
  int rooms = 0;             // of the room category
  double room_area_median_m2 = 0;
  double corridor_share = 0;    // corridor cells / floor cells
  double corridor_width_m = 0;  // median over corridor rooms of twice their largest wall distance
  int doors = 0;                // doors to corridors (the map builder's)
  double door_width_median_m = 0;
  // Share of a room's cells (its semantic cells and the holes among them) that the png blocks:
  // furniture, pillars and inner walls (the .mat's walls include furniture in some areas).
  double room_furniture = 0;
  double corridor_furniture = 0;  // the same in corridors
  double overhead_clutter = 0;    // share of free png cells that the .mat's clutter marks
};
FloorStats MeasureFloor(const Area& area);

}  // namespace gnbench
