#pragma once
// Writes the .mat layer of a map bundle in the upstream format (maps README, "area_data in the
// .mat file"), for generated areas: the demo area and procedural floors.
#include <string>
#include <vector>

#include "server/area/grid.h"

namespace gnbench {

struct MatRoom {
  std::string name;  // "office_4"
  int id = 0;        // its value in the semantic map
};

// area_data with occupancy_grid (uint8: 0 wall, 254 free), clutter_grid (uint8: 1 obstacle),
// semantic_map (double room ids), rooms (name, id, points, bounding_box, MATLAB 1-based) and
// resolution. `header`: the file's text header; matio's default (nullptr) holds the time of
// writing, a fixed one makes the file depend on its contents alone. Throws std::runtime_error
// naming `path` when it cannot be written.
void WriteAreaMat(const std::string& path, const Grid<uint8_t>& occupancy,
                  const Grid<uint8_t>& clutter, const Grid<int>& semantic,
                  const std::vector<MatRoom>& rooms, double resolution,
                  const char* header = nullptr);

}  // namespace gnbench
