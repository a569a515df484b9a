// The topological map builder: rooms and doors: each passable cell labelled by its room, and the
// doors between rooms.
#include "server/area/topo_builder_state.h"

namespace gnbench::topo {

void Builder::Label() {
  kind_.resize(area_.rooms.size());
  std::unordered_map<int, int> index_of_id;
  for (size_t i = 0; i < area_.rooms.size(); ++i) {
    const Room& r = area_.rooms[i];
    index_of_id[r.id] = static_cast<int>(i);
    // invalid_rooms only keeps tasks out of a room; the robot may still pass through it.
    kind_[i] = r.category == PlaceCategory::kRoom ? Kind::kRoom : Kind::kCorridor;
  }
  passable_ = Grid<uint8_t>(rows_, cols_, 0);
  label_ = Grid<int>(rows_, cols_, -1);
  std::deque<Pixel> queue;
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      if (area_.obstacles.at(r, c) != Cell::kFree || area_.clearance.at(r, c) < o_.clearance)
        continue;
      passable_.at(r, c) = 1;
      auto it = index_of_id.find(area_.semantic.at(r, c));
      if (it != index_of_id.end()) {
        label_.at(r, c) = it->second;
        queue.push_back({r, c});
      }
    }
  }
  // Free cells of no room within label_reach of one (door frames, gaps between the rooms'
  // outlines) take the label of the nearest labelled free cell, through free space. Farther
  // ones (outside the building) stay out of every room.
  Grid<int> steps(rows_, cols_, 0);
  const int reach = static_cast<int>(std::lround(o_.label_reach / res_));
  while (!queue.empty()) {
    const Pixel p = queue.front();
    queue.pop_front();
    if (steps.at(p.row, p.col) >= reach) continue;
    for (const auto& d : kN4) {
      const int r = p.row + d[0], c = p.col + d[1];
      if (!In(r, c) || !passable_.at(r, c) || label_.at(r, c) >= 0) continue;
      label_.at(r, c) = label_.at(p.row, p.col);
      steps.at(r, c) = steps.at(p.row, p.col) + 1;
      queue.push_back({r, c});
    }
  }
}

Vec Builder::GrowMean(const std::vector<Pixel>& seeds, int room, int depth) const {
  std::map<std::pair<int, int>, int> seen;
  std::deque<Pixel> queue;
  Vec sum(0, 0);
  for (const Pixel& s : seeds) {
    if (seen.emplace(std::make_pair(s.row, s.col), 0).second) queue.push_back(s);
  }
  while (!queue.empty()) {
    const Pixel p = queue.front();
    queue.pop_front();
    sum += Vec(p.row, p.col);
    const int dist = seen[{p.row, p.col}];
    if (dist >= depth) continue;
    for (const auto& d : kN4) {
      const int r = p.row + d[0], c = p.col + d[1];
      if (!In(r, c) || !passable_.at(r, c)) continue;
      const bool ok = room >= 0 ? label_.at(r, c) == room : KindAt(r, c) == Kind::kCorridor;
      if (!ok || seen.count({r, c})) continue;
      seen[{r, c}] = dist + 1;
      queue.push_back({r, c});
    }
  }
  return sum / static_cast<double>(std::max<size_t>(1, seen.size()));
}

Vec Builder::InsideRoom(const Pixel& from, const Vec& dir, int room,
                        std::initializer_list<double> depths, const Vec& fallback) const {
  for (double d : depths) {
    const Vec p = Vec(from.row, from.col) + dir * (d / res_);
    const int r = static_cast<int>(std::lround(p.x())), c = static_cast<int>(std::lround(p.y()));
    if (In(r, c) && passable_.at(r, c) && label_.at(r, c) == room) return Vec(r, c);
  }
  return fallback;
}

void Builder::FindDoors() {
  // Room cells next to a corridor cell, grouped into openings (8-connected).
  Grid<int> portal(rows_, cols_, -1);  // room index at portal cells
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      if (!passable_.at(r, c) || KindAt(r, c) != Kind::kRoom) continue;
      for (const auto& d : kN4) {
        const int rr = r + d[0], cc = c + d[1];
        if (In(rr, cc) && passable_.at(rr, cc) && KindAt(rr, cc) == Kind::kCorridor) {
          portal.at(r, c) = label_.at(r, c);
        }
      }
    }
  }
  Grid<uint8_t> seen(rows_, cols_, 0);
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      if (portal.at(r, c) < 0 || seen.at(r, c)) continue;
      Door door;
      door.room = portal.at(r, c);
      std::deque<Pixel> queue{{r, c}};
      seen.at(r, c) = 1;
      while (!queue.empty()) {
        const Pixel p = queue.front();
        queue.pop_front();
        door.cells.push_back(p);
        for (const auto& d : kN8) {
          const int rr = p.row + d[0], cc = p.col + d[1];
          if (!In(rr, cc) || seen.at(rr, cc) || portal.at(rr, cc) != door.room) continue;
          seen.at(rr, cc) = 1;
          queue.push_back({rr, cc});
        }
      }
      if (door.cells.size() < 3) continue;  // a squeeze between two obstacles, not a door
      std::sort(door.cells.begin(), door.cells.end(), [](const Pixel& a, const Pixel& b) {
        return std::tie(a.row, a.col) < std::tie(b.row, b.col);
      });
      door.doorway = door.cells[0];
      for (const Pixel& p : door.cells) {
        if (area_.clearance.at(p.row, p.col) >
            area_.clearance.at(door.doorway.row, door.doorway.col)) {
          door.doorway = p;
        }
        for (const auto& d : kN4) {
          const int rr = p.row + d[0], cc = p.col + d[1];
          if (In(rr, cc) && passable_.at(rr, cc) && KindAt(rr, cc) == Kind::kCorridor) {
            door.outside.push_back({rr, cc});
          }
        }
      }
      const int depth = static_cast<int>(std::lround(1.0 / res_));
      Vec dir = GrowMean(door.cells, door.room, depth) - GrowMean(door.outside, -1, depth);
      if (dir.norm() < 1e-9) dir = Vec(1, 0);
      dir.normalize();
      door.inward = HeadingOf(dir);
      const Vec at(door.doorway.row, door.doorway.col);
      const double d = o_.door_depth;
      door.node = InsideRoom(door.doorway, dir, door.room, {d, 0.75 * d, 1.25 * d, 0.5 * d}, at);
      // Its width: the opening's extent across the inward direction, plus the clearance the
      // passable cells keep from its jambs on either side.
      const Vec across(-dir.y(), dir.x());
      double lo = 1e18, hi = -1e18;
      for (const Pixel& p : door.cells) {
        const double t = across.dot(Vec(p.row, p.col));
        lo = std::min(lo, t);
        hi = std::max(hi, t);
      }
      door.width = (hi - lo + 1) * res_ + 2 * o_.clearance;
      doors_.push_back(std::move(door));
    }
  }
}

}  // namespace gnbench::topo
