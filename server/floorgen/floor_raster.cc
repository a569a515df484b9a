// The floor generator: walls, furniture and overhead clutter drawn into the layers.
#include "server/floorgen/floor_builder.h"

namespace gnbench::floorgen {

// The regions' bounds, and every rectangle shifted so that they lie a margin of 1 m inside the
// layers.
void FloorBuilder::ShiftToBounds() {
  bounds_ = regions_[0].rect;
  for (const Region& g : regions_) {
    bounds_.r0 = std::min(bounds_.r0, g.rect.r0);
    bounds_.c0 = std::min(bounds_.c0, g.rect.c0);
    bounds_.r1 = std::max(bounds_.r1, g.rect.r1);
    bounds_.c1 = std::max(bounds_.c1, g.rect.c1);
  }
  const int margin = Cells(1.0);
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
}

// Each cell's region: corridors first, then open spaces and lobbies over them, then rooms.
void FloorBuilder::PaintRegions(int rows, int cols) {
  region_ = Grid<int>(rows, cols, -1);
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
}

// Free space in the png, walls where regions meet, openings at the doors.
void FloorBuilder::DrawWalls(int rows, int cols) {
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

void FloorBuilder::Raster() {
  ShiftToBounds();
  const int margin = Cells(1.0);
  const int rows = bounds_.rows() + 2 * margin, cols = bounds_.cols() + 2 * margin;
  PaintRegions(rows, cols);
  DrawWalls(rows, cols);
}

void FloorBuilder::Block(const Rect& r, bool overhead) {
  for (int rr = r.r0; rr < r.r1; ++rr) {
    for (int cc = r.c0; cc < r.c1; ++cc) {
      if (!region_.contains(rr, cc) || region_.at(rr, cc) < 0 || walls_.at(rr, cc)) continue;
      clutter_.at(rr, cc) = 1;
      if (!overhead) png_.at(rr, cc) = 0;
    }
  }
}

bool FloorBuilder::Keeps(const Rect& r) const {
  for (const Door& d : doors_) {
    if (d.keep.Overlaps(r, 2)) return false;
  }
  return true;
}

// An open space: a few tables.
void FloorBuilder::FurnishOpenSpace(const Rect& in) {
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
}

// A hallway: cabinets, radiators and pillars along its walls, the walls' bumps, and at times an
// overhead sign across it.
void FloorBuilder::FurnishHallway(const Region& g, const Rect& in) {
  const bool horizontal = g.rect.cols() > g.rect.rows();
  const int len = horizontal ? in.cols() : in.rows();
  // A box against the wall of `side`, `at` to `at + l` along the corridor and `d` deep, from
  // `inset` cells off the wall; only where the wall runs its whole length (not across a
  // junction or an opening into an open space) and not within `door_pad` of a door.
  auto against_wall = [&](int side, int at, int d, int l, int inset, int door_pad) {
    const int r0 = in.r0 - inset, c0 = in.c0 - inset, r1 = in.r1 + inset, c1 = in.c1 + inset;
    const Rect b = horizontal
                       ? Rect{side ? r1 - d : r0, in.c0 + at, side ? r1 : r0 + d, in.c0 + at + l}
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
}

// A room: furniture against each wall, clear of the doors' approach; a table in the middle of a
// large one; table tops and shelves above the robot.
void FloorBuilder::FurnishRoom(const Rect& in) {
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

void FloorBuilder::Furnish() {
  for (size_t i = 0; i < regions_.size(); ++i) {
    const Region& g = regions_[i];
    const Rect in{g.rect.r0 + 2, g.rect.c0 + 2, g.rect.r1 - 2, g.rect.c1 - 2};
    if (!g.corridor) {
      FurnishRoom(in);
    } else if (g.name.rfind("hallway", 0) != 0) {
      FurnishOpenSpace(in);
    } else {
      FurnishHallway(g, in);
    }
  }
}

}  // namespace gnbench::floorgen
