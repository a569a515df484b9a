// The floor generator: corridors, rooms and their doors.
#include "server/floorgen/floor_builder.h"

namespace gnbench::floorgen {

int FloorBuilder::AddRegion(const std::string& prefix, const Rect& r, bool corridor) {
  regions_.push_back({prefix + "_" + std::to_string(++counts_[prefix]), r, corridor});
  return static_cast<int>(regions_.size()) - 1;
}

Rect FloorBuilder::CorridorRect(const Segment& s) const {
  const int h = width_ / 2;
  return s.horizontal ? Rect{s.centre - h, s.a, s.centre - h + width_, s.b}
                      : Rect{s.a, s.centre - h, s.b, s.centre - h + width_};
}

void FloorBuilder::AddSegment(bool horizontal, int centre, int a, int b) {
  Segment s{horizontal, centre, std::min(a, b), std::max(a, b), -1};
  s.region = AddRegion("hallway", CorridorRect(s), true);
  segments_.push_back(s);
}

void FloorBuilder::Layout() {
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
      AddRegion(rng_.Chance(0.5) ? "lounge" : "openspace", Rect{-sh / 2, c0, sh - sh / 2, c0 + sw},
                true);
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

bool FloorBuilder::Free(const Rect& r) const {
  for (const Region& g : regions_) {
    if (g.rect.Overlaps(r, g.corridor ? 0 : 0)) return false;
  }
  return true;
}

std::string FloorBuilder::RoomKind(int along_cells) {
  const double u = rng_.Uniform(0, 1);
  if (along_cells >= Cells(5.0) && u < 0.15) return "conferenceRoom";
  if (u < 0.25) return "WC";
  if (u < 0.31) return "copyRoom";
  if (u < 0.36) return "pantry";
  if (u < 0.42) return "storage";
  return "office";
}

void FloorBuilder::Rooms() {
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

void FloorBuilder::AddDoors(int room, const Segment& s, int side, int along) {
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

}  // namespace gnbench::floorgen
