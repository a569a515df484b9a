#include "tests/area/drawn_area.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "server/area/topo_map.h"

namespace gnbench::testing {
namespace {

void AddRooms(const Drawing& d, Area& area, std::map<char, int>& id_of) {
  int next = 1;
  for (const auto& [letter, name] : d.rooms) {
    Room room;
    room.id = next++;
    room.name = name;
    room.prefix = name.substr(0, name.rfind('_'));
    const auto category = CategoryOfPrefix(room.prefix);
    if (!category) throw std::invalid_argument("drawing: no category for " + name);
    room.category = *category;
    room.enclosed = IsEnclosedRoomPrefix(room.prefix);
    room.bbox_min = {area.rows, area.cols};
    id_of[letter] = room.id;
    area.rooms.push_back(room);
  }
}

}  // namespace

Area DrawnArea(const Drawing& d) {
  Area area;
  area.name = "drawn";
  area.meta.resolution = d.resolution;
  area.rows = static_cast<int>(d.rows.size()) * d.cell_px;
  area.cols = static_cast<int>(d.rows.empty() ? 0 : d.rows[0].size()) * d.cell_px;
  area.png = Grid<uint8_t>(area.rows, area.cols, 205);
  area.obstacles = Grid<Cell>(area.rows, area.cols, Cell::kUnknown);
  area.walls = Grid<uint8_t>(area.rows, area.cols, 0);
  area.clutter = Grid<uint8_t>(area.rows, area.cols, 0);
  area.semantic = Grid<int>(area.rows, area.cols, 0);
  std::map<char, int> id_of;
  AddRooms(d, area, id_of);
  for (int r = 0; r < area.rows; ++r) {
    for (int c = 0; c < area.cols; ++c) {
      const char ch = d.rows[r / d.cell_px].at(c / d.cell_px);
      const char room = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      if (ch == ' ') continue;
      const bool furniture = ch != room;
      const bool wall = ch == '#';
      area.obstacles.at(r, c) = wall || furniture ? Cell::kOccupied : Cell::kFree;
      area.png.at(r, c) = wall || furniture ? 0 : 254;
      area.walls.at(r, c) = wall;
      area.clutter.at(r, c) = furniture;
      if (id_of.count(room)) area.semantic.at(r, c) = id_of[room];
    }
  }
  Grid<uint8_t> not_free(area.rows, area.cols);
  for (size_t i = 0; i < not_free.data.size(); ++i)
    not_free.data[i] = area.obstacles.data[i] != Cell::kFree;
  const Grid<float> cells = DistanceTransform(not_free);
  area.clearance = Grid<float>(area.rows, area.cols);
  for (size_t i = 0; i < cells.data.size(); ++i)
    area.clearance.data[i] = static_cast<float>(cells.data[i] * d.resolution);
  area.IndexRooms();
  for (Room& room : area.rooms) {
    for (int r = 0; r < area.rows; ++r) {
      for (int c = 0; c < area.cols; ++c) {
        if (area.semantic.at(r, c) != room.id) continue;
        ++room.cells;
        room.bbox_min = {std::min(room.bbox_min.row, r), std::min(room.bbox_min.col, c)};
        room.bbox_max = {std::max(room.bbox_max.row, r), std::max(room.bbox_max.col, c)};
      }
    }
    for (const Eigen::Vector2d& corner : TraceOuterBoundary(area.semantic, room.id))
      room.polygon.push_back(area.PixelToWorld(corner.x() - 0.5, corner.y() - 0.5));
  }
  return area;
}

Pixel CellCentre(const Drawing& d, int row, int col) {
  return {row * d.cell_px + d.cell_px / 2, col * d.cell_px + d.cell_px / 2};
}

Drawing OfficeAndHallway(bool east) {
  Drawing d;
  const std::string wall(40, '#');
  d.rows.push_back(wall);
  for (int i = 0; i < 14; ++i) d.rows.push_back("#" + std::string(20, 'o') + std::string(19, '#'));
  d.rows.push_back("########.....###########################");
  d.rows.back().resize(40);
  for (int i = 0; i < 7; ++i) {
    const char end = east && i > 0 && i < 6 ? '.' : '#';
    d.rows.push_back("#" + std::string(30, 'h') + end + std::string(7, east ? 'p' : '#') + "#");
  }
  d.rows.push_back(wall);
  d.rooms = {{'h', "hallway_1"}, {'o', "office_1"}};
  if (east) d.rooms['p'] = "office_2";
  return d;
}

}  // namespace gnbench::testing
