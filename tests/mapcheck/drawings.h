#pragma once
// The drawn areas of the map check's tests (tests/area/drawn_area.h: 0.2 m a character).
#include "tests/area/drawn_area.h"

namespace gnbench::testing {

// Two offices on a 7.6 m hallway: office_1 above its west part, office_2 at its east end.
inline Drawing TwoOffices() { return OfficeAndHallway(true); }

// Two parallel hallways 1.4 m wide and 11.6 m long, joined at their east end; office_1 (6 x 2 m)
// between them opens onto both, office_2 above the upper one, office_3 below the lower one, their
// doors 3.8 m apart along the hallways. The fewest edges from office_2 to office_3 pass through
// office_1: out of office_2, east to office_1's upper door, out of its lower door, east to
// office_3.
inline Drawing TwoDoorRoom() {
  Drawing d;
  const int w = 60, connector = 52;
  // A row: `west` from column 1, then `fill` up to the east wall, the connector's 7 columns `link`.
  auto row = [&](const std::string& west, char fill, char link) {
    std::string r = "#" + west;
    while (static_cast<int>(r.size()) < w - 1) {
      const int c = static_cast<int>(r.size());
      r += c >= connector && c < connector + 7 ? link : fill;
    }
    return r + "#";
  };
  auto door = [&](int from, char link) {
    std::string west(30, '#');
    for (int c = from; c < from + 5; ++c) west[c] = '.';
    return row(west, '#', link);
  };
  d.rows.push_back(std::string(w, '#'));
  for (int i = 0; i < 10; ++i) d.rows.push_back(row(std::string(30, 'p'), '#', '#'));
  d.rows.push_back(door(2, '#'));
  for (int i = 0; i < 7; ++i) d.rows.push_back(row(std::string(30, 'h'), 'h', 'h'));
  d.rows.push_back(door(21, 'h'));
  for (int i = 0; i < 10; ++i) d.rows.push_back(row(std::string(30, 'o'), '#', 'h'));
  d.rows.push_back(door(2, 'h'));
  for (int i = 0; i < 7; ++i) d.rows.push_back(row(std::string(30, 'g'), 'g', 'g'));
  d.rows.push_back(door(21, '#'));
  for (int i = 0; i < 10; ++i) d.rows.push_back(row(std::string(30, 'q'), '#', '#'));
  d.rows.push_back(std::string(w, '#'));
  d.rooms = {{'h', "hallway_1"},
             {'g', "hallway_2"},
             {'o', "office_1"},
             {'p', "office_2"},
             {'q', "office_3"}};
  return d;
}

}  // namespace gnbench::testing

namespace gnbench {
// The drawing's area with the builder's map (map_check_test.cc).
Area Built(const testing::Drawing& d);
// The two offices' built map with a stray pair of corridor nodes (hallway_1-9r and -9l) halfway
// between its stations, joined to both: plans skip it, but the robot passes it.
Area WithStrayStation(const Area& built);
}  // namespace gnbench
