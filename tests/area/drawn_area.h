#pragma once
// Small areas drawn in characters, for the topological map builder's stage tests: each character
// is a square of `cell_px` pixels. '#' is a wall; a lowercase letter is a free cell of the room
// the legend names for it; its uppercase twin is furniture in that room (occupied in the png, not
// a wall in the .mat); '.' is free space of no room; ' ' is unknown.
#include <map>
#include <string>
#include <vector>

#include "server/area/area.h"

namespace gnbench::testing {

struct Drawing {
  std::vector<std::string> rows;
  std::map<char, std::string> rooms;  // letter -> room name ("office_1", "hallway_2")
  int cell_px = 4;
  double resolution = 0.05;  // m per pixel
};

// The area as LoadArea would make it from such a bundle, without a topological map.
Area DrawnArea(const Drawing& d);

// An office (4 x 2.8 m) above the west part of a 7.6 m hallway, its doorway 1 m wide; `east`
// adds a second office at the hallway's east end, through a doorway in its end wall.
Drawing OfficeAndHallway(bool east);

// The pixel at the centre of character (row, col) of the drawing.
Pixel CellCentre(const Drawing& d, int row, int col);

}  // namespace gnbench::testing
