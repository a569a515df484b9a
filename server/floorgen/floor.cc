#include "server/floorgen/floor.h"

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

namespace gnbench {
namespace {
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

int Cells(double metres) { return static_cast<int>(std::lround(metres / kRes)); }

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

  FloorResult Write(const std::string& out_dir) {
    Layout();
    Rooms();
    Raster();
    Furnish();
    return Files(out_dir);
  }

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

  int AddRegion(const std::string& prefix, const Rect& r, bool corridor) {
    regions_.push_back({prefix + "_" + std::to_string(++counts_[prefix]), r, corridor});
    return static_cast<int>(regions_.size()) - 1;
  }

  Rect CorridorRect(const Segment& s) const {
    const int h = width_ / 2;
    return s.horizontal ? Rect{s.centre - h, s.a, s.centre - h + width_, s.b}
                        : Rect{s.a, s.centre - h, s.b, s.centre - h + width_};
  }

  void AddSegment(bool horizontal, int centre, int a, int b) {
    Segment s{horizontal, centre, std::min(a, b), std::max(a, b), -1};
    s.region = AddRegion("hallway", CorridorRect(s), true);
    segments_.push_back(s);
  }

  // ------------------------------------------------------------------ corridors
  void Layout() {
    const FloorLayout kinds[] = {FloorLayout::kStraight,  FloorLayout::kL,
                                 FloorLayout::kT,         FloorLayout::kLoop,
                                 FloorLayout::kOpenSpace, FloorLayout::kLobby};
    const double weights[] = {0.15, 0.2, 0.2, 0.2, 0.125, 0.125};
    double u = rng_.Uniform(0, 1);
    layout_ = kinds[5];
    for (int i = 0; i < 6; ++i) {
      if (u < weights[i]) {
        layout_ = kinds[i];
        break;
      }
      u -= weights[i];
    }
    width_ = Cells(rng_.Uniform(1.8, 2.6));
    const int h = width_ / 2;
    switch (layout_) {
      case FloorLayout::kStraight:
        AddSegment(true, 0, 0, Cells(rng_.Uniform(24, 40)));
        break;
      case FloorLayout::kL: {
        const int l1 = Cells(rng_.Uniform(16, 28)), l2 = Cells(rng_.Uniform(14, 24));
        AddSegment(true, 0, 0, l1);
        AddSegment(false, l1 - h, -l2, -h);
        break;
      }
      case FloorLayout::kT: {
        const int l1 = Cells(rng_.Uniform(24, 36)), l2 = Cells(rng_.Uniform(10, 20));
        const int at = static_cast<int>(l1 * rng_.Uniform(0.35, 0.65));
        AddSegment(true, 0, 0, l1);
        AddSegment(false, at, -l2, -h);
        break;
      }
      case FloorLayout::kLoop: {
        const int a = Cells(rng_.Uniform(20, 32)), b = Cells(rng_.Uniform(12, 18));
        AddSegment(true, 0, 0, a);
        AddSegment(true, b, 0, a);
        AddSegment(false, h, h, b - h);
        AddSegment(false, a - h, h, b - h);
        break;
      }
      case FloorLayout::kOpenSpace: {
        const int l = Cells(rng_.Uniform(26, 38));
        const int sw = Cells(rng_.Uniform(6, 9)), sh = Cells(rng_.Uniform(5, 8));
        const int c0 = l / 2 - sw / 2;
        AddSegment(true, 0, 0, c0);
        AddSegment(true, 0, c0 + sw, l);
        AddRegion(rng_.Chance(0.5) ? "lounge" : "openspace",
                  Rect{-sh / 2, c0, sh - sh / 2, c0 + sw}, true);
        break;
      }
      case FloorLayout::kLobby: {
        const int l1 = Cells(rng_.Uniform(24, 36)), l2 = Cells(rng_.Uniform(10, 18));
        const int s = Cells(rng_.Uniform(4.5, 6.5));
        const int at = static_cast<int>(l1 * rng_.Uniform(0.35, 0.65));
        AddSegment(true, 0, 0, at - s / 2);
        AddSegment(true, 0, at - s / 2 + s, l1);
        AddSegment(false, at, -l2, -s / 2);
        AddRegion("lobby", Rect{-s / 2, at - s / 2, s - s / 2, at - s / 2 + s}, true);
        break;
      }
    }
  }

  // ------------------------------------------------------------------ rooms
  bool Free(const Rect& r) const {
    for (const Region& g : regions_) {
      if (g.rect.Overlaps(r, g.corridor ? 0 : 0)) return false;
    }
    return true;
  }

  std::string RoomKind(int along_cells) {
    const double u = rng_.Uniform(0, 1);
    if (along_cells >= Cells(5.0) && u < 0.15) return "conferenceRoom";
    if (u < 0.25) return "WC";
    if (u < 0.31) return "copyRoom";
    if (u < 0.36) return "pantry";
    if (u < 0.42) return "storage";
    return "office";
  }

  void Rooms() {
    for (const Segment& s : std::vector<Segment>(segments_)) {
      const Rect c = CorridorRect(s);
      for (int side = 0; side < 2; ++side) {
        int at = s.a + Cells(0.3);
        while (at < s.b - Cells(2.5)) {
          if (rng_.Chance(0.2)) {  // a stretch of bare wall
            at += Cells(rng_.Uniform(1.0, 3.0));
            continue;
          }
          // At least 2.5 m along: a shorter draw is widened. Only the corridor's end is too
          // short for a room (a short draw used to end the side: floors without rooms).
          int along = std::max(Cells(rng_.Uniform(2.4, 4.0)), Cells(2.5));
          if (rng_.Chance(0.12)) along = Cells(rng_.Uniform(5.0, 8.0));
          along = std::min(along, s.b - at);
          if (along < Cells(2.5)) break;
          int depth = Cells(rng_.Uniform(2.8, 4.6));
          bool placed = false;
          for (; depth >= Cells(2.8); depth -= Cells(0.4)) {
            Rect r;
            if (s.horizontal) {
              r = side == 0 ? Rect{c.r0 - depth, at, c.r0, at + along}
                            : Rect{c.r1, at, c.r1 + depth, at + along};
            } else {
              r = side == 0 ? Rect{at, c.c0 - depth, at + along, c.c0}
                            : Rect{at, c.c1, at + along, c.c1 + depth};
            }
            if (!Free(r)) continue;
            const int room = AddRegion(RoomKind(along), r, false);
            AddDoors(room, s, side, along);
            placed = true;
            break;
          }
          at += placed ? along : Cells(1.0);
        }
      }
    }
  }

  // One door (two in some wide rooms) in the wall the room shares with the corridor.
  void AddDoors(int room, const Segment& s, int side, int along) {
    const Rect& r = regions_[room].rect;
    const int n = along >= Cells(5.0) && rng_.Chance(0.25) ? 2 : 1;
    for (int k = 0; k < n; ++k) {
      const int dw = Cells(rng_.Uniform(0.7, 0.85));
      const int lo = Cells(0.35) + (along * k) / n;
      const int hi = (along * (k + 1)) / n - Cells(0.35) - dw;
      if (hi < lo) continue;
      const int off = rng_.Int(lo, hi);
      const int keep_depth = Cells(1.8), pad = Cells(0.4);
      Door d;
      d.room = room;
      if (s.horizontal) {
        const int c0 = r.c0 + off, c1 = c0 + dw;
        const int wall = side == 0 ? r.r1 : r.r0;  // the boundary row with the corridor
        d.span = {wall - 3, c0, wall + 3, c1};
        d.keep = side == 0 ? Rect{r.r1 - keep_depth, c0 - pad, r.r1, c1 + pad}
                           : Rect{r.r0, c0 - pad, r.r0 + keep_depth, c1 + pad};
      } else {
        const int r0 = r.r0 + off, r1 = r0 + dw;
        const int wall = side == 0 ? r.c1 : r.c0;
        d.span = {r0, wall - 3, r1, wall + 3};
        d.keep = side == 0 ? Rect{r0 - pad, r.c1 - keep_depth, r1 + pad, r.c1}
                           : Rect{r0 - pad, r.c0, r1 + pad, r.c0 + keep_depth};
      }
      doors_.push_back(d);
    }
  }

  // ------------------------------------------------------------------ layers
  Rect bounds_;

  void Raster() {
    bounds_ = regions_[0].rect;
    for (const Region& g : regions_) {
      bounds_.r0 = std::min(bounds_.r0, g.rect.r0);
      bounds_.c0 = std::min(bounds_.c0, g.rect.c0);
      bounds_.r1 = std::max(bounds_.r1, g.rect.r1);
      bounds_.c1 = std::max(bounds_.c1, g.rect.c1);
    }
    const int margin = Cells(1.0);
    const int rows = bounds_.rows() + 2 * margin, cols = bounds_.cols() + 2 * margin;
    const int dr = margin - bounds_.r0, dc = margin - bounds_.c0;
    auto shift = [&](Rect& r) {
      r.r0 += dr;
      r.r1 += dr;
      r.c0 += dc;
      r.c1 += dc;
    };
    for (Region& g : regions_) shift(g.rect);
    for (Door& d : doors_) {
      shift(d.span);
      shift(d.keep);
    }
    for (Segment& s : segments_) {
      if (s.horizontal) {
        s.centre += dr;
        s.a += dc;
        s.b += dc;
      } else {
        s.centre += dc;
        s.a += dr;
        s.b += dr;
      }
    }
    region_ = Grid<int>(rows, cols, -1);
    // Corridors first, then open spaces and lobbies over them, then rooms.
    for (int pass = 0; pass < 3; ++pass) {
      for (size_t i = 0; i < regions_.size(); ++i) {
        const Region& g = regions_[i];
        const bool hall = g.corridor && g.name.rfind("hallway", 0) == 0;
        const int p = hall ? 0 : g.corridor ? 1 : 2;
        if (p != pass) continue;
        for (int r = g.rect.r0; r < g.rect.r1; ++r) {
          for (int c = g.rect.c0; c < g.rect.c1; ++c) region_.at(r, c) = static_cast<int>(i);
        }
      }
    }
    png_ = Grid<uint8_t>(rows, cols, 205);
    walls_ = Grid<uint8_t>(rows, cols, 0);
    clutter_ = Grid<uint8_t>(rows, cols, 0);
    auto is_corridor = [&](int g) { return g >= 0 && regions_[g].corridor; };
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        const int g = region_.at(r, c);
        if (g < 0) continue;
        png_.at(r, c) = 254;
        // A wall where a neighbour within one cell lies in another region (not between two
        // corridors) or outside: walls two to three cells (0.1-0.15 m) thick.
        for (int rr = r - 1; rr <= r + 1; ++rr) {
          for (int cc = c - 1; cc <= c + 1; ++cc) {
            const int o = region_.contains(rr, cc) ? region_.at(rr, cc) : -1;
            if (o != g && !(is_corridor(o) && is_corridor(g))) walls_.at(r, c) = 1;
          }
        }
      }
    }
    for (const Door& d : doors_) {
      for (int r = d.span.r0; r < d.span.r1; ++r) {
        for (int c = d.span.c0; c < d.span.c1; ++c) {
          if (!region_.contains(r, c)) continue;
          const int g = region_.at(r, c);
          if (g == d.room || is_corridor(g)) walls_.at(r, c) = 0;
        }
      }
    }
    for (size_t i = 0; i < walls_.data.size(); ++i) {
      if (walls_.data[i]) {
        png_.data[i] = 0;
        clutter_.data[i] = 1;
      }
    }
  }

  void Block(const Rect& r, bool overhead = false) {
    for (int rr = r.r0; rr < r.r1; ++rr) {
      for (int cc = r.c0; cc < r.c1; ++cc) {
        if (!region_.contains(rr, cc) || region_.at(rr, cc) < 0 || walls_.at(rr, cc)) continue;
        clutter_.at(rr, cc) = 1;
        if (!overhead) png_.at(rr, cc) = 0;
      }
    }
  }

  bool Keeps(const Rect& r) const {
    for (const Door& d : doors_) {
      if (d.keep.Overlaps(r, 2)) return false;
    }
    return true;
  }

  // Desks and shelves along the walls, a table in larger rooms; bins along the corridors; now and
  // then an overhead sign that only the .mat's clutter shows.
  void Furnish() {
    for (size_t i = 0; i < regions_.size(); ++i) {
      const Region& g = regions_[i];
      const Rect in{g.rect.r0 + 2, g.rect.c0 + 2, g.rect.r1 - 2, g.rect.c1 - 2};
      if (g.corridor) {
        if (g.name.rfind("hallway", 0) != 0) {
          // open spaces: a few tables
          const int n = rng_.Int(1, 4);
          for (int k = 0; k < n; ++k) {
            const int h = Cells(rng_.Uniform(0.6, 1.4)), w = Cells(rng_.Uniform(0.6, 1.6));
            const int r0 =
                rng_.Int(in.r0 + Cells(1.2), std::max(in.r0 + Cells(1.2), in.r1 - Cells(1.2) - h));
            const int c0 =
                rng_.Int(in.c0 + Cells(1.2), std::max(in.c0 + Cells(1.2), in.c1 - Cells(1.2) - w));
            const Rect t{r0, c0, r0 + h, c0 + w};
            if (Keeps(t)) Block(t);
          }
          continue;
        }
        const bool horizontal = g.rect.cols() > g.rect.rows();
        const int len = horizontal ? in.cols() : in.rows();
        // A box against the wall of `side`, `at` to `at + l` along the corridor and `d` deep, from
        // `inset` cells off the wall; only where the wall runs its whole length (not across a
        // junction or an opening into an open space) and not within `door_pad` of a door.
        auto against_wall = [&](int side, int at, int d, int l, int inset, int door_pad) {
          const int r0 = in.r0 - inset, c0 = in.c0 - inset, r1 = in.r1 + inset, c1 = in.c1 + inset;
          const Rect b =
              horizontal ? Rect{side ? r1 - d : r0, in.c0 + at, side ? r1 : r0 + d, in.c0 + at + l}
                         : Rect{in.r0 + at, side ? c1 - d : c0, in.r0 + at + l, side ? c1 : c0 + d};
          for (const Door& door : doors_) {
            if (door.span.Overlaps(b, door_pad)) return;
          }
          for (int k = 0; k < l; ++k) {
            const int r = horizontal ? (side ? in.r1 + 1 : in.r0 - 2) : in.r0 + at + k;
            const int c = horizontal ? in.c0 + at + k : (side ? in.c1 + 1 : in.c0 - 2);
            if (!walls_.contains(r, c) || !walls_.at(r, c)) return;
          }
          Block(b);
        };
        // Cabinets, radiators and pillars along both walls, none in front of a door.
        for (int side = 0; side < 2; ++side) {
          for (int at = Cells(rng_.Uniform(0.5, 3)); at < len - Cells(1.3);
               at += Cells(rng_.Uniform(1.5, 3.5))) {
            const int d = Cells(rng_.Uniform(0.15, 0.35)), l = Cells(rng_.Uniform(0.3, 1.2));
            against_wall(side, at, d, l, 0, Cells(1.0));
          }
        }
        // The walls' own irregularities, which the real areas' scans show (docs/floors.md):
        // shallow bumps, 0.05-0.2 m off the wall, along both walls.
        for (int side = 0; side < 2; ++side) {
          for (int at = Cells(rng_.Uniform(0, 1)); at < len - Cells(0.2);
               at += Cells(rng_.Uniform(0.7, 2.3))) {
            const int d = Cells(rng_.Uniform(0.05, 0.2)), l = Cells(rng_.Uniform(0.2, 1.0));
            against_wall(side, at, d + 1, l, 1, Cells(0.3));
          }
        }
        if (rng_.Chance(0.3)) {
          const int at = rng_.Int(0, std::max(0, len - Cells(0.3)));
          Block(horizontal ? Rect{in.r0, in.c0 + at, in.r1, in.c0 + at + Cells(0.2)}
                           : Rect{in.r0 + at, in.c0, in.r0 + at + Cells(0.2), in.c1},
                true);
        }
        continue;
      }
      // Rooms: furniture against each wall, clear of the doors' approach.
      for (int wall = 0; wall < 4; ++wall) {
        const bool across = wall < 2;  // top/bottom walls run along columns
        const int len = across ? in.cols() : in.rows();
        for (int piece = 0; piece < 2; ++piece) {
          if (!rng_.Chance(0.17)) continue;
          const int depth = Cells(rng_.Uniform(0.5, 0.8));
          const int l = std::min(len - Cells(0.6), Cells(rng_.Uniform(1.0, 2.2)));
          if (l < Cells(0.6)) continue;
          const int off = rng_.Int(0, len - l);
          Rect f;
          switch (wall) {
            case 0:
              f = {in.r0, in.c0 + off, in.r0 + depth, in.c0 + off + l};
              break;
            case 1:
              f = {in.r1 - depth, in.c0 + off, in.r1, in.c0 + off + l};
              break;
            case 2:
              f = {in.r0 + off, in.c0, in.r0 + off + l, in.c0 + depth};
              break;
            default:
              f = {in.r0 + off, in.c1 - depth, in.r0 + off + l, in.c1};
              break;
          }
          if (Keeps(f)) Block(f);
        }
      }
      if (in.rows() >= Cells(4.4) && in.cols() >= Cells(4.4) && rng_.Chance(0.4)) {
        const int h = std::min(Cells(rng_.Uniform(0.8, 2.0)), in.rows() - Cells(3.4));
        const int w = std::min(Cells(rng_.Uniform(0.8, 2.4)), in.cols() - Cells(3.4));
        const Rect t{in.r0 + (in.rows() - h) / 2, in.c0 + (in.cols() - w) / 2,
                     in.r0 + (in.rows() - h) / 2 + h, in.c0 + (in.cols() - w) / 2 + w};
        if (h > 0 && w > 0 && Keeps(t)) Block(t);
      }
      // Table tops and shelves above the robot: in the .mat's clutter, free in the png.
      const int tables = rng_.Int(1, 3);
      for (int k = 0; k < tables; ++k) {
        const int h = static_cast<int>(in.rows() * rng_.Uniform(0.4, 0.7));
        const int w = static_cast<int>(in.cols() * rng_.Uniform(0.4, 0.7));
        const int r0 = rng_.Int(in.r0, in.r1 - h), c0 = rng_.Int(in.c0, in.c1 - w);
        Block(Rect{r0, c0, r0 + h, c0 + w}, true);
      }
    }
  }

  // ------------------------------------------------------------------ files
  FloorResult Files(const std::string& out_dir) {
    FloorResult result;
    result.name = options_.name.empty() ? "floor_" + std::to_string(seed_) : options_.name;
    result.layout = layout_;
    fs::create_directories(out_dir);
    const fs::path dir(out_dir);
    const std::string stem = result.name;
    WritePngGray((dir / (stem + ".png")).string(), png_);
    Grid<uint8_t> occupancy(png_.rows, png_.cols, 254);
    for (size_t i = 0; i < walls_.data.size(); ++i) {
      if (walls_.data[i]) occupancy.data[i] = 0;
    }
    Grid<int> semantic(png_.rows, png_.cols, 0);
    for (size_t i = 0; i < region_.data.size(); ++i) {
      if (region_.data[i] >= 0 && !walls_.data[i]) semantic.data[i] = region_.data[i] + 1;
    }
    std::vector<MatRoom> rooms;
    for (size_t i = 0; i < regions_.size(); ++i) {
      rooms.push_back({regions_[i].name, static_cast<int>(i) + 1});
      result.rooms += !regions_[i].corridor;
    }
    WriteAreaMat((dir / (stem + ".mat")).string(), occupancy, clutter_, semantic, rooms, kRes,
                 "MATLAB 5.0 MAT-file, written by gnbench-make-floor");
    const std::string graph = stem + "_graph_auto.json";
    const std::string yaml = (dir / (stem + ".yaml")).string();
    {
      std::ofstream y(yaml);
      y << "image: " << stem << ".png\n"
        << "resolution: 0.050000\n"
        << "origin: [0.000000, 0.000000, 0.000000]\n"
        << "negate: 0\n"
        << "occupied_thresh: 0.65\n"
        << "free_thresh: 0.196\n"
        << "mat_filepath: " << stem << ".mat\n";
      if (!y) throw std::runtime_error(yaml + ": cannot write the file");
    }
    {
      const Area layers = LoadArea(yaml, GraphLoad::kSkip);
      const TopoBuildResult built = BuildTopoMap(layers, FloorTopoOptions());
      std::ofstream g(dir / graph);
      g << built.graph.dump() << "\n";
      if (!g) throw std::runtime_error((dir / graph).string() + ": cannot write the file");
      g.close();
      WriteAreaYaml(layers, yaml, (dir / graph).string());
    }
    const Area area = LoadArea(yaml);
    result.yaml_path = yaml;
    WriteTasks(area, (dir / (stem + "_tasks.json")).string(), result);
    return result;
  }

  // Room-to-room tasks as the authors' are: a start anywhere clear in the start room, at least
  // 1.2 m from its door node, facing the plan's first edge within 20 degrees.
  void WriteTasks(const Area& area, const std::string& path, FloorResult& result) {
    std::vector<const Room*> rooms;
    for (const Room& r : area.rooms) {
      if (r.node >= 0 && r.enclosed) rooms.push_back(&r);
    }
    nlohmann::ordered_json tasks;
    tasks["area"] = result.name;
    tasks["pixel_order"] = "row,col";
    tasks["tasks"] = nlohmann::json::array();
    auto cell_in = [&](const Room& room, double min_door_m) {
      std::vector<Pixel> cells;
      const Node& node = area.topo.nodes[room.node];
      for (int r = room.bbox_min.row; r <= room.bbox_max.row; ++r) {
        for (int c = room.bbox_min.col; c <= room.bbox_max.col; ++c) {
          if (area.semantic.at(r, c) != room.id || area.clearance.at(r, c) < 0.3) continue;
          const Eigen::Vector2d w = area.PixelToWorld(r, c);
          bool far = true;
          for (int e : area.topo.out_edges[node.index]) {
            const Node& door = area.topo.nodes[area.topo.edges[e].target];
            far = far && (door.world - w).norm() >= min_door_m;
          }
          if (far) cells.push_back({r, c});
        }
      }
      if (cells.empty()) return area.WorldToPixel(node.world);
      return cells[rng_.Int(0, static_cast<int>(cells.size()) - 1)];
    };
    for (int k = 0; k < options_.tasks * 4 && result.tasks < options_.tasks && rooms.size() >= 2;
         ++k) {
      const int a = rng_.Int(0, static_cast<int>(rooms.size()) - 1);
      int b = rng_.Int(0, static_cast<int>(rooms.size()) - 2);
      if (b >= a) ++b;
      AuthorTask t;
      t.start_room = rooms[a]->name;
      t.end_room = rooms[b]->name;
      t.start_px = cell_in(*rooms[a], 1.2);
      t.end_px = cell_in(*rooms[b], 0.0);
      const ConvertedTask c = ConvertAuthorTask(area, t);
      if (!c.plan || c.plan->edges.empty()) continue;
      const double heading =
          area.topo.edges[c.plan->edges[0]].heading + Radians(rng_.Uniform(-20.0, 20.0));
      tasks["tasks"].push_back({{"start_room", t.start_room},
                                {"end_room", t.end_room},
                                {"start_px", {t.start_px.row, t.start_px.col}},
                                {"end_px", {t.end_px.row, t.end_px.col}},
                                {"start_orientation", WrapAngle(heading)}});
      ++result.tasks;
    }
    std::ofstream f(path);
    f << tasks.dump(1) << "\n";
    if (!f) throw std::runtime_error(path + ": cannot write the file");
  }
};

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
  return FloorBuilder(seed, options).Write(out_dir);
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
