#include "server/floorgen/floor.h"

#include <algorithm>
#include <cmath>

#include "server/floorgen/floor_builder.h"

namespace gnbench {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
}

}  // namespace

const char* FloorLayoutName(FloorLayout l) {
  switch (l) {
    case FloorLayout::kStraight:
      return "straight";
    case FloorLayout::kL:
      return "L";
    case FloorLayout::kT:
      return "T";
    case FloorLayout::kLoop:
      return "loop";
    case FloorLayout::kOpenSpace:
      return "open space";
    case FloorLayout::kLobby:
      return "lobby";
  }
  return "?";
}

TopoBuildOptions FloorTopoOptions() {
  TopoBuildOptions o;
  o.exit_back_angle = 180.0;
  return o;
}

FloorResult MakeFloor(uint64_t seed, const std::string& out_dir, const FloorOptions& options) {
  return floorgen::FloorBuilder(seed, options).Write(out_dir);
}

FloorStats MeasureFloor(const Area& area) {
  FloorStats s;
  s.area = area.name;
  const double cell = area.resolution() * area.resolution();
  int floor = 0, corridor = 0, free_cells = 0, overhead = 0;
  int room_cells = 0, room_furniture = 0, corridor_cells = 0, corridor_furniture = 0;
  std::vector<double> areas, widths;
  for (int r = 0; r < area.rows; ++r) {
    for (int c = 0; c < area.cols; ++c) {
      const bool is_free = area.obstacles.at(r, c) == Cell::kFree;
      free_cells += is_free;
      overhead += is_free && area.clutter.at(r, c);
    }
  }
  // A room is its semantic cells and the holes among them (the semantic map leaves out what
  // stands in the room): the cells of its box that its outside cannot reach.
  for (const Room& room : area.rooms) {
    const int r0 = std::max(0, room.bbox_min.row - 1), c0 = std::max(0, room.bbox_min.col - 1);
    const int r1 = std::min(area.rows - 1, room.bbox_max.row + 1);
    const int c1 = std::min(area.cols - 1, room.bbox_max.col + 1);
    const int h = r1 - r0 + 1, w = c1 - c0 + 1;
    if (h <= 0 || w <= 0) continue;
    std::vector<uint8_t> outside(static_cast<size_t>(h) * w, 0);
    std::vector<std::pair<int, int>> stack;
    auto push = [&](int r, int c) {
      const size_t i = static_cast<size_t>(r - r0) * w + (c - c0);
      if (outside[i] || area.semantic.at(r, c) == room.id) return;
      outside[i] = 1;
      stack.push_back({r, c});
    };
    for (int r = r0; r <= r1; ++r) push(r, c0), push(r, c1);
    for (int c = c0; c <= c1; ++c) push(r0, c), push(r1, c);
    while (!stack.empty()) {
      const auto [r, c] = stack.back();
      stack.pop_back();
      if (r > r0) push(r - 1, c);
      if (r < r1) push(r + 1, c);
      if (c > c0) push(r, c - 1);
      if (c < c1) push(r, c + 1);
    }
    int cells = 0, furniture = 0;
    float widest = 0;
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) {
        if (outside[static_cast<size_t>(r - r0) * w + (c - c0)]) continue;
        ++cells;
        furniture += area.obstacles.at(r, c) != Cell::kFree;
        widest = std::max(widest, area.clearance.at(r, c));
      }
    }
    floor += cells;
    if (room.category == PlaceCategory::kRoom) {
      ++s.rooms;
      areas.push_back(cells * cell);
      room_cells += cells;
      room_furniture += furniture;
    } else {
      corridor += cells;
      corridor_cells += cells;
      corridor_furniture += furniture;
      widths.push_back(2 * widest);
    }
  }
  s.floor_area_m2 = floor * cell;
  s.corridor_share = floor ? static_cast<double>(corridor) / floor : 0;
  s.room_furniture = room_cells ? static_cast<double>(room_furniture) / room_cells : 0;
  s.corridor_furniture =
      corridor_cells ? static_cast<double>(corridor_furniture) / corridor_cells : 0;
  s.overhead_clutter = free_cells ? static_cast<double>(overhead) / free_cells : 0;
  s.room_area_median_m2 = Median(areas);
  s.corridor_width_m = Median(widths);
  const TopoBuildStats built = BuildTopoMap(area).stats;
  s.doors = built.doors;
  s.door_width_median_m = Median(built.door_widths_m);
  return s;
}

}  // namespace gnbench
