#pragma once
// The floor generator's state (internal to server/floorgen): one FloorBuilder per seed, its steps
// defined by file: floor_layout.cc (corridors, rooms and doors), floor_raster.cc (walls, furniture
// and overhead clutter drawn into the layers), floor_files.cc (the bundle's files and tasks).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>

#include "server/area/bundle.h"
#include "server/area/image_io.h"
#include "server/area/mat_writer.h"
#include "server/area/tasks.h"
#include "server/area/topo_builder.h"
#include "server/common/angles.h"
#include "server/floorgen/floor.h"

namespace gnbench::floorgen {

namespace fs = std::filesystem;

constexpr double kRes = 0.05;

// Draws from the standard's mt19937_64, whose output the standard fixes, with our own mapping to
// ranges (the standard distributions may differ between libraries).
class Rng {
 public:
  explicit Rng(uint64_t seed) : g_(seed) {}
  double Uniform(double a, double b) {
    return a + (b - a) * static_cast<double>(g_() >> 11) * (1.0 / 9007199254740992.0);
  }
  int Int(int a, int b) {  // inclusive
    return a + static_cast<int>(g_() % static_cast<uint64_t>(b - a + 1));
  }
  bool Chance(double p) { return Uniform(0, 1) < p; }

 private:
  std::mt19937_64 g_;
};

inline int Cells(double metres) { return static_cast<int>(std::lround(metres / kRes)); }

struct Rect {
  int r0, c0, r1, c1;  // rows [r0, r1), cols [c0, c1)
  bool Overlaps(const Rect& o, int pad = 0) const {
    return r0 - pad < o.r1 && o.r0 - pad < r1 && c0 - pad < o.c1 && o.c0 - pad < c1;
  }
  int rows() const { return r1 - r0; }
  int cols() const { return c1 - c0; }
};

struct Region {
  std::string name;
  Rect rect;
  bool corridor = false;
};

struct Door {
  int room = 0;  // region index
  Rect span;     // cells carved through the wall
  Rect keep;     // cells inside the room kept free of furniture
};

class FloorBuilder {
 public:
  FloorBuilder(uint64_t seed, const FloorOptions& options) : rng_(seed), options_(options) {
    seed_ = seed;
  }

  FloorResult Write(const std::string& out_dir);

 private:
  Rng rng_;
  FloorOptions options_;
  uint64_t seed_ = 0;
  FloorLayout layout_ = FloorLayout::kStraight;
  int width_ = 0;  // corridor width, cells
  struct Segment {
    bool horizontal;
    int centre;  // row (horizontal) or col (vertical) of the centre line
    int a, b;    // extent along it
    int region;  // its hallway
  };
  std::vector<Segment> segments_;
  std::vector<Region> regions_;
  std::vector<Door> doors_;
  std::map<std::string, int> counts_;
  Grid<int> region_;  // region index per cell, -1 outside
  Grid<uint8_t> png_, walls_, clutter_;

  int AddRegion(const std::string& prefix, const Rect& r, bool corridor);

  Rect CorridorRect(const Segment& s) const;

  void AddSegment(bool horizontal, int centre, int a, int b);

  // ------------------------------------------------------------------ corridors
  void Layout();

  // ------------------------------------------------------------------ rooms
  bool Free(const Rect& r) const;

  std::string RoomKind(int along_cells);

  void Rooms();

  // One door (two in some wide rooms) in the wall the room shares with the corridor.
  void AddDoors(int room, const Segment& s, int side, int along);

  // ------------------------------------------------------------------ layers
  Rect bounds_;

  void Raster();
  void ShiftToBounds();
  void PaintRegions(int rows, int cols);
  void DrawWalls(int rows, int cols);

  void Block(const Rect& r, bool overhead = false);

  bool Keeps(const Rect& r) const;

  // Desks and shelves along the walls, a table in larger rooms; bins along the corridors; now and
  // then an overhead sign that only the .mat's clutter shows.
  void Furnish();
  void FurnishOpenSpace(const Rect& in);
  void FurnishHallway(const Region& g, const Rect& in);
  void FurnishRoom(const Rect& in);

  // ------------------------------------------------------------------ files
  FloorResult Files(const std::string& out_dir);

  // Room-to-room tasks as the authors' are: a start anywhere clear in the start room, at least
  // 1.2 m from its door node, facing the plan's first edge within 20 degrees.
  void WriteTasks(const Area& area, const std::string& path, FloorResult& result);
};

}  // namespace gnbench::floorgen
