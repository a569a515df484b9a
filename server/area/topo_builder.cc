#include "server/area/topo_builder.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

#include "server/area/tasks.h"
#include "server/common/angles.h"

namespace gnbench {
namespace {

// (row, col) offsets: 4-neighbourhood, then the 8-neighbourhood in Zhang-Suen's order from north.
constexpr int kN4[4][2] = {{-1, 0}, {0, 1}, {1, 0}, {0, -1}};
constexpr int kN8[8][2] = {{-1, 0}, {-1, 1}, {0, 1}, {1, 1}, {1, 0}, {1, -1}, {0, -1}, {-1, -1}};

using Vec = Eigen::Vector2d;  // (row, col) in pixels, unless named world

enum class Kind { kNone, kRoom, kCorridor };

// Heading in the world frame of a pixel displacement (rows grow downwards, y upwards).
double HeadingOf(const Vec& d) { return std::atan2(-d.x(), d.y()); }
// A unit pixel displacement of a world heading.
Vec PixelDirection(double heading) { return {-std::sin(heading), std::cos(heading)}; }

// 'r', 'l', 'u' or 'd': the image axis closest to a world heading.
char DirectionLetter(double heading) {
  const double c = std::cos(heading), s = std::sin(heading);
  if (std::abs(c) >= std::abs(s)) return c >= 0 ? 'r' : 'l';
  return s >= 0 ? 'u' : 'd';
}

struct Door {
  int room = 0;                // index into area.rooms
  Pixel doorway;               // the clearest cell of the opening, room side
  std::vector<Pixel> cells;    // room-side cells of the opening
  std::vector<Pixel> outside;  // corridor-side cells of the opening
  double inward = 0.0;         // world heading from the corridor into the room
  Vec node;                    // door node, pixels
  double width = 0.0;          // m
  int vertex = -1;             // transition it attaches to
  std::string name;
  int node_index = -1;
};

struct Branch {
  int a = -1, b = -1;       // vertices at path.front() and path.back()
  std::vector<Pixel> path;  // skeleton pixels, a to b
  std::vector<double> arc;  // metres from path.front()
  bool alive = true;
  double length() const { return arc.empty() ? 0.0 : arc.back(); }
};

enum class VertexKind { kJunction, kCorner, kDoor, kEnd };

struct Vertex {
  Vec pos;                    // pixels
  std::vector<int> branches;  // a self-loop appears twice
  std::vector<int> doors;
  VertexKind kind = VertexKind::kJunction;
  bool alive = true;
  double reach = 0.0;  // m along its corridors that belong to it (half an opening's width)
  bool tip = false;    // an end of the thinned skeleton itself (not one left by cutting)
};

struct Station {
  int branch = -1;
  double t = 0.0;                   // arc position
  Vec pos;                          // pixels
  double heading = 0;               // world heading of travel from branch.a to branch.b
  std::string region;               // corridor room it lies in
  int forward = -1, backward = -1;  // node indices: towards b, towards a
};

class Builder {
 public:
  Builder(const Area& area, const TopoBuildOptions& o)
      : area_(area), o_(o), res_(area.resolution()), rows_(area.rows), cols_(area.cols) {}

  TopoBuildResult Run() {
    Label();
    FindDoors();
    Skeleton();
    BuildGraph();
    for (size_t v = 0; v < vertices_.size(); ++v)
      vertices_[v].tip = Degree(static_cast<int>(v)) == 1;
    ConnectRegions();
    Simplify();
    AttachDoors();
    SplitCorners();
    PlaceStations();
    return Emit();
  }

 private:
  const Area& area_;
  const TopoBuildOptions& o_;
  const double res_;
  const int rows_, cols_;
  std::vector<Kind> kind_;  // per room index
  Grid<uint8_t> passable_;
  Grid<int> label_;         // room index per passable cell, -1 none
  Grid<uint8_t> corridor_;  // passable corridor cells, holes filled
  Grid<uint8_t> skeleton_;
  Grid<int> region_;  // corridor room index of each corridor_ cell
  std::vector<Door> doors_;
  std::vector<Vertex> vertices_;
  std::vector<Branch> branches_;
  std::vector<Station> stations_;
  TopoBuildStats stats_;

  bool In(int r, int c) const { return r >= 0 && c >= 0 && r < rows_ && c < cols_; }
  Kind KindAt(int r, int c) const {
    const int l = label_.at(r, c);
    return l < 0 ? Kind::kNone : kind_[l];
  }
  double Clearance(const Vec& p) const {
    const int r = std::clamp(static_cast<int>(std::lround(p.x())), 0, rows_ - 1);
    const int c = std::clamp(static_cast<int>(std::lround(p.y())), 0, cols_ - 1);
    return area_.clearance.at(r, c);
  }

  // ------------------------------------------------------------------ rooms and free space
  void Label() {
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

  // Cells reached from `seeds` through passable cells of room `room` (or any corridor when
  // room < 0) within `depth` cells; their mean.
  Vec GrowMean(const std::vector<Pixel>& seeds, int room, int depth) const {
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

  // The first of `depths` (metres along `dir` from `from`) that lands on a passable cell of
  // `room`; `fallback` when none does.
  Vec InsideRoom(const Pixel& from, const Vec& dir, int room, std::initializer_list<double> depths,
                 const Vec& fallback) const {
    for (double d : depths) {
      const Vec p = Vec(from.row, from.col) + dir * (d / res_);
      const int r = static_cast<int>(std::lround(p.x())), c = static_cast<int>(std::lround(p.y()));
      if (In(r, c) && passable_.at(r, c) && label_.at(r, c) == room) return Vec(r, c);
    }
    return fallback;
  }

  void FindDoors() {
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

  // ------------------------------------------------------------------ corridor skeleton
  void Skeleton() {
    // The corridors' shape is their walls' (the .mat's full-height occupancy and what the png
    // leaves unknown), not their furniture's: a lounge full of tables is still one corridor.
    Grid<uint8_t> wall(rows_, cols_, 0);
    for (int r = 0; r < rows_; ++r) {
      for (int c = 0; c < cols_; ++c) {
        wall.at(r, c) = area_.walls.at(r, c) || area_.obstacles.at(r, c) == Cell::kUnknown;
      }
    }
    const Grid<float> wall_distance = DistanceTransform(wall);
    std::unordered_map<int, int> index_of_id;
    for (size_t i = 0; i < area_.rooms.size(); ++i) index_of_id[area_.rooms[i].id] = i;
    corridor_ = Grid<uint8_t>(rows_, cols_, 0);
    for (int r = 0; r < rows_; ++r) {
      for (int c = 0; c < cols_; ++c) {
        Kind k = KindAt(r, c);
        if (label_.at(r, c) < 0) {
          auto it = index_of_id.find(area_.semantic.at(r, c));
          if (it != index_of_id.end()) k = kind_[it->second];
        }
        corridor_.at(r, c) =
            (passable_.at(r, c) && k == Kind::kCorridor) ||
            (k == Kind::kCorridor && wall_distance.at(r, c) * res_ >= o_.clearance &&
             (label_.at(r, c) < 0 || KindAt(r, c) == Kind::kCorridor));
      }
    }
    // Fill small enclosed holes (furniture, pillars).
    const double max_cells = o_.max_hole_area / (res_ * res_);
    Grid<uint8_t> seen(rows_, cols_, 0);
    for (int r = 0; r < rows_; ++r) {
      for (int c = 0; c < cols_; ++c) {
        if (corridor_.at(r, c) || seen.at(r, c)) continue;
        std::vector<Pixel> part;
        bool border = false;
        std::deque<Pixel> queue{{r, c}};
        seen.at(r, c) = 1;
        while (!queue.empty()) {
          const Pixel p = queue.front();
          queue.pop_front();
          part.push_back(p);
          if (p.row == 0 || p.col == 0 || p.row == rows_ - 1 || p.col == cols_ - 1) border = true;
          for (const auto& d : kN4) {
            const int rr = p.row + d[0], cc = p.col + d[1];
            if (!In(rr, cc) || seen.at(rr, cc) || corridor_.at(rr, cc)) continue;
            seen.at(rr, cc) = 1;
            queue.push_back({rr, cc});
          }
        }
        if (!border && part.size() < max_cells) {
          for (const Pixel& p : part) corridor_.at(p.row, p.col) = 1;
        }
      }
    }
    // Each corridor room is thinned on its own, so that a wide room meeting a corridor does not
    // pull the corridor's centre line into it; ConnectRegions joins them where they meet.
    region_ = Grid<int>(rows_, cols_, -1);
    std::deque<Pixel> queue;
    for (int r = 0; r < rows_; ++r) {
      for (int c = 0; c < cols_; ++c) {
        if (!corridor_.at(r, c)) continue;
        int l = label_.at(r, c);
        if (l < 0) {
          auto it = index_of_id.find(area_.semantic.at(r, c));
          if (it != index_of_id.end()) l = it->second;
        }
        if (l >= 0 && kind_[l] == Kind::kCorridor) {
          region_.at(r, c) = l;
          queue.push_back({r, c});
        }
      }
    }
    while (!queue.empty()) {
      const Pixel p = queue.front();
      queue.pop_front();
      for (const auto& d : kN4) {
        const int r = p.row + d[0], c = p.col + d[1];
        if (!In(r, c) || !corridor_.at(r, c) || region_.at(r, c) >= 0) continue;
        region_.at(r, c) = region_.at(p.row, p.col);
        queue.push_back({r, c});
      }
    }
    skeleton_ = corridor_;
    for (int r = 0; r < rows_; ++r) {
      for (int c = 0; c < cols_; ++c) {
        if (!corridor_.at(r, c)) continue;
        for (const auto& d : kN4) {
          const int rr = r + d[0], cc = c + d[1];
          if (In(rr, cc) && corridor_.at(rr, cc) && region_.at(rr, cc) != region_.at(r, c)) {
            skeleton_.at(r, c) = 0;
          }
        }
      }
    }
    // Zhang-Suen thinning.
    for (int r = 0; r < rows_; ++r) {
      skeleton_.at(r, 0) = skeleton_.at(r, cols_ - 1) = 0;
    }
    for (int c = 0; c < cols_; ++c) skeleton_.at(0, c) = skeleton_.at(rows_ - 1, c) = 0;
    std::vector<Pixel> remove;
    for (bool changed = true; changed;) {
      changed = false;
      for (int pass = 0; pass < 2; ++pass) {
        remove.clear();
        for (int r = 1; r < rows_ - 1; ++r) {
          for (int c = 1; c < cols_ - 1; ++c) {
            if (!skeleton_.at(r, c)) continue;
            int p[8];
            for (int k = 0; k < 8; ++k) p[k] = skeleton_.at(r + kN8[k][0], c + kN8[k][1]);
            const int b = std::accumulate(p, p + 8, 0);
            if (b < 2 || b > 6) continue;
            int a = 0;
            for (int k = 0; k < 8; ++k) a += !p[k] && p[(k + 1) % 8];
            if (a != 1) continue;
            // p[0] north, p[2] east, p[4] south, p[6] west.
            if (pass == 0 && (p[0] && p[2] && p[4])) continue;
            if (pass == 0 && (p[2] && p[4] && p[6])) continue;
            if (pass == 1 && (p[0] && p[2] && p[6])) continue;
            if (pass == 1 && (p[0] && p[4] && p[6])) continue;
            remove.push_back({r, c});
          }
        }
        for (const Pixel& q : remove) skeleton_.at(q.row, q.col) = 0;
        changed = changed || !remove.empty();
      }
    }
  }

  // Open spaces (lounge, openspace) are hubs: their medial axis wanders among their furniture and
  // corners, so they are crossed in straight lines between their openings instead. So is a
  // corridor room that thins to no branch at all (a lobby about as wide as it is long thins to a
  // point): without it the corridors that open onto it would not meet.
  bool IsHub(int region) const {
    return region >= 0 &&
           (area_.rooms[region].category == PlaceCategory::kOpenSpace || branchless_.count(region));
  }
  std::set<int> branchless_;  // corridor rooms whose skeleton has no branch (ConnectRegions)

  int SkeletonDegree(int r, int c) const {
    int n = 0;
    for (const auto& d : kN8) {
      const int rr = r + d[0], cc = c + d[1];
      n += In(rr, cc) && skeleton_.at(rr, cc);
    }
    return n;
  }

  void FinishBranch(Branch& b) {
    b.arc.assign(b.path.size(), 0.0);
    for (size_t i = 1; i < b.path.size(); ++i) {
      const double dr = b.path[i].row - b.path[i - 1].row, dc = b.path[i].col - b.path[i - 1].col;
      b.arc[i] = b.arc[i - 1] + std::hypot(dr, dc) * res_;
    }
  }

  int AddBranch(int a, int b, std::vector<Pixel> path) {
    Branch br;
    br.a = a;
    br.b = b;
    br.path = std::move(path);
    FinishBranch(br);
    branches_.push_back(std::move(br));
    const int id = static_cast<int>(branches_.size()) - 1;
    vertices_[a].branches.push_back(id);
    vertices_[b].branches.push_back(id);
    return id;
  }

  void BuildGraph() {
    for (int r = 0; r < rows_; ++r) {
      for (int c = 0; c < cols_; ++c) {
        if (skeleton_.at(r, c) && IsHub(region_.at(r, c))) skeleton_.at(r, c) = 0;
      }
    }
    Grid<int> vertex_of(rows_, cols_, -1);
    // Vertex pixels: ends and junctions of the skeleton, clustered (8-connected).
    for (int r = 0; r < rows_; ++r) {
      for (int c = 0; c < cols_; ++c) {
        if (!skeleton_.at(r, c) || vertex_of.at(r, c) >= 0 || SkeletonDegree(r, c) == 2) continue;
        const int id = static_cast<int>(vertices_.size());
        vertices_.emplace_back();
        std::deque<Pixel> queue{{r, c}};
        vertex_of.at(r, c) = id;
        Vec sum(0, 0);
        int n = 0;
        while (!queue.empty()) {
          const Pixel p = queue.front();
          queue.pop_front();
          sum += Vec(p.row, p.col);
          ++n;
          for (const auto& d : kN8) {
            const int rr = p.row + d[0], cc = p.col + d[1];
            if (!In(rr, cc) || !skeleton_.at(rr, cc) || vertex_of.at(rr, cc) >= 0 ||
                SkeletonDegree(rr, cc) == 2)
              continue;
            vertex_of.at(rr, cc) = id;
            queue.push_back({rr, cc});
          }
        }
        vertices_[id].pos = sum / n;
      }
    }
    Grid<uint8_t> visited(rows_, cols_, 0);
    auto trace = [&](int v, const Pixel& from, const Pixel& first) {
      std::vector<Pixel> path{from, first};
      visited.at(first.row, first.col) = 1;
      Pixel prev = from, cur = first;
      for (;;) {
        bool moved = false;
        for (const auto& d : kN8) {
          const int rr = cur.row + d[0], cc = cur.col + d[1];
          if (!In(rr, cc) || !skeleton_.at(rr, cc) || (rr == prev.row && cc == prev.col)) continue;
          if (vertex_of.at(rr, cc) >= 0) {
            // The cluster it started from, seen again at once, is not the other end.
            if (vertex_of.at(rr, cc) == v && path.size() <= 3) continue;
            path.push_back({rr, cc});
            AddBranch(v, vertex_of.at(rr, cc), std::move(path));
            return;
          }
          if (visited.at(rr, cc)) continue;
          visited.at(rr, cc) = 1;
          path.push_back({rr, cc});
          prev = cur;
          cur = {rr, cc};
          moved = true;
          break;
        }
        if (!moved) return;  // ran into pixels traced from the other side: dropped
      }
    };
    std::set<std::pair<int, int>> direct;
    for (int r = 0; r < rows_; ++r) {
      for (int c = 0; c < cols_; ++c) {
        const int v = vertex_of.at(r, c);
        if (v < 0) continue;
        for (const auto& d : kN8) {
          const int rr = r + d[0], cc = c + d[1];
          if (!In(rr, cc) || !skeleton_.at(rr, cc)) continue;
          const int w = vertex_of.at(rr, cc);
          if (w >= 0) {
            if (w != v && direct.insert({std::min(v, w), std::max(v, w)}).second) {
              AddBranch(v, w, {{r, c}, {rr, cc}});
            }
            continue;
          }
          if (!visited.at(rr, cc)) trace(v, {r, c}, {rr, cc});
        }
      }
    }
    // Rings without any end or junction: a vertex at their first pixel.
    for (int r = 0; r < rows_; ++r) {
      for (int c = 0; c < cols_; ++c) {
        if (!skeleton_.at(r, c) || visited.at(r, c) || vertex_of.at(r, c) >= 0) continue;
        const int id = static_cast<int>(vertices_.size());
        vertices_.emplace_back();
        vertices_[id].pos = Vec(r, c);
        vertex_of.at(r, c) = id;
        visited.at(r, c) = 1;
        for (const auto& d : kN8) {
          const int rr = r + d[0], cc = c + d[1];
          if (In(rr, cc) && skeleton_.at(rr, cc) && !visited.at(rr, cc)) {
            trace(id, {r, c}, {rr, cc});
            break;
          }
        }
      }
    }
  }

  int Degree(int v) const { return static_cast<int>(vertices_[v].branches.size()); }

  int NewVertex(const Vec& pos) {
    vertices_.emplace_back();
    vertices_.back().pos = pos;
    return static_cast<int>(vertices_.size()) - 1;
  }

  // The pixels of the straight segment from a to b, both ends included.
  static std::vector<Pixel> Line(const Vec& a, const Vec& b) {
    std::vector<Pixel> path;
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm())));
    for (int k = 0; k <= steps; ++k) {
      const Vec p = a + (b - a) * (static_cast<double>(k) / steps);
      const Pixel px{static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y()))};
      if (path.empty() || !(path.back() == px)) path.push_back(px);
    }
    return path;
  }

  // The vertex at path index i of branch b: its end vertex, or a new one splitting it.
  int VertexAt(int b, size_t i) {
    const Branch& br = branches_[b];
    if (i == 0) return br.a;
    if (i + 1 >= br.path.size()) return br.b;
    return Split(b, i, VertexKind::kJunction);
  }

  // Where two corridor rooms meet (an opening between their cells), a branch joins the nearest
  // points of their centre lines through the opening's middle.
  void ConnectRegions() {
    std::set<int> with_branch;
    for (const Branch& b : branches_) {
      if (b.alive)
        with_branch.insert(
            region_.at(b.path[b.path.size() / 2].row, b.path[b.path.size() / 2].col));
    }
    for (size_t i = 0; i < area_.rooms.size(); ++i) {
      if (kind_[i] == Kind::kCorridor && !with_branch.count(static_cast<int>(i)))
        branchless_.insert(static_cast<int>(i));
    }
    Grid<int> portal(rows_, cols_, -1);  // index of the (a, b) pair
    std::vector<std::pair<int, int>> pairs;
    std::map<std::pair<int, int>, int> pair_index;
    for (int r = 0; r < rows_; ++r) {
      for (int c = 0; c < cols_; ++c) {
        if (!corridor_.at(r, c)) continue;
        for (const auto& d : kN4) {
          const int rr = r + d[0], cc = c + d[1];
          if (!In(rr, cc) || !corridor_.at(rr, cc) || region_.at(rr, cc) == region_.at(r, c))
            continue;
          const auto key = std::make_pair(std::min(region_.at(r, c), region_.at(rr, cc)),
                                          std::max(region_.at(r, c), region_.at(rr, cc)));
          auto it = pair_index.emplace(key, static_cast<int>(pairs.size())).first;
          if (it->second == static_cast<int>(pairs.size())) pairs.push_back(key);
          portal.at(r, c) = it->second;
        }
      }
    }
    Grid<uint8_t> seen(rows_, cols_, 0);
    struct Opening {
      std::vector<Pixel> cells;
      int a, b;
    };
    std::vector<Opening> openings;
    for (int r = 0; r < rows_; ++r) {
      for (int c = 0; c < cols_; ++c) {
        if (portal.at(r, c) < 0 || seen.at(r, c)) continue;
        Opening o;
        o.a = pairs[portal.at(r, c)].first;
        o.b = pairs[portal.at(r, c)].second;
        std::deque<Pixel> queue{{r, c}};
        seen.at(r, c) = 1;
        while (!queue.empty()) {
          const Pixel p = queue.front();
          queue.pop_front();
          o.cells.push_back(p);
          for (const auto& d : kN8) {
            const int rr = p.row + d[0], cc = p.col + d[1];
            if (!In(rr, cc) || seen.at(rr, cc) || portal.at(rr, cc) != portal.at(r, c)) continue;
            seen.at(rr, cc) = 1;
            queue.push_back({rr, cc});
          }
        }
        if (o.cells.size() >= 3) openings.push_back(std::move(o));
      }
    }
    std::map<int, std::vector<int>> hub_portals;  // by hub region: vertices at its openings
    for (const Opening& o : openings) {
      // The opening's middle: its cell nearest its centroid.
      Vec centroid(0, 0);
      for (const Pixel& p : o.cells) centroid += Vec(p.row, p.col);
      centroid /= static_cast<double>(o.cells.size());
      Pixel mid = o.cells[0];
      for (const Pixel& p : o.cells) {
        if ((Vec(p.row, p.col) - centroid).norm() < (Vec(mid.row, mid.col) - centroid).norm())
          mid = p;
      }
      int portal_vertex = -1;
      auto at_mid = [&]() {
        if (portal_vertex < 0) portal_vertex = NewVertex(Vec(mid.row, mid.col));
        return portal_vertex;
      };
      // The nearest skeleton pixel of each room, through that room's cells; a hub's is the
      // opening itself.
      int ends[2] = {-1, -1};
      for (int side = 0; side < 2; ++side) {
        const int region = side == 0 ? o.a : o.b;
        if (IsHub(region)) {
          ends[side] = at_mid();
          hub_portals[region].push_back(ends[side]);
          continue;
        }
        std::map<std::pair<int, int>, std::pair<int, size_t>> where;
        for (size_t b = 0; b < branches_.size(); ++b) {
          if (!branches_[b].alive) continue;
          const auto& path = branches_[b].path;
          if (region_.at(path[path.size() / 2].row, path[path.size() / 2].col) != region) continue;
          for (size_t i = 0; i < path.size(); ++i) {
            where.emplace(std::make_pair(path[i].row, path[i].col),
                          std::make_pair(static_cast<int>(b), i));
          }
        }
        std::set<std::pair<int, int>> visited{{mid.row, mid.col}};
        std::deque<Pixel> queue{mid};
        while (!queue.empty()) {
          const Pixel p = queue.front();
          queue.pop_front();
          auto w = where.find({p.row, p.col});
          if (w != where.end()) {
            ends[side] = VertexAt(w->second.first, w->second.second);
            break;
          }
          for (const auto& d : kN4) {
            const int r = p.row + d[0], c = p.col + d[1];
            if (!In(r, c) || !corridor_.at(r, c) || region_.at(r, c) != region) continue;
            if (visited.insert({r, c}).second) queue.push_back({r, c});
          }
        }
      }
      if (ends[0] < 0 || ends[1] < 0 || ends[0] == ends[1]) continue;
      // A door opposite any part of a wide opening opens onto the junction it makes.
      double width = 0;
      for (const Pixel& p : o.cells) {
        width = std::max(width, (Vec(p.row, p.col) - Vec(mid.row, mid.col)).norm() * res_);
      }
      for (int v : ends) vertices_[v].reach = std::max(vertices_[v].reach, width);
      // A straight path from one to the other through the opening's middle.
      std::vector<Pixel> path = Line(vertices_[ends[0]].pos, Vec(mid.row, mid.col));
      const std::vector<Pixel> rest = Line(Vec(mid.row, mid.col), vertices_[ends[1]].pos);
      path.insert(path.end(), rest.begin() + 1, rest.end());
      if (path.size() >= 2) AddBranch(ends[0], ends[1], std::move(path));
    }
    // Each hub: straight between two openings; from each to its middle when it has more; from
    // its one opening to its clearest cell.
    for (auto& [region, portals] : hub_portals) {
      std::sort(portals.begin(), portals.end());
      portals.erase(std::unique(portals.begin(), portals.end()), portals.end());
      if (portals.size() == 2) {
        AddBranch(portals[0], portals[1],
                  Line(vertices_[portals[0]].pos, vertices_[portals[1]].pos));
        continue;
      }
      Vec centre(0, 0);
      if (portals.size() == 1) {
        double best = -1;
        for (int r = 0; r < rows_; ++r) {
          for (int c = 0; c < cols_; ++c) {
            if (region_.at(r, c) != region || !passable_.at(r, c)) continue;
            if (area_.clearance.at(r, c) > best) {
              best = area_.clearance.at(r, c);
              centre = Vec(r, c);
            }
          }
        }
        if (best < 0) continue;
      } else {
        for (int v : portals) centre += vertices_[v].pos;
        centre /= static_cast<double>(portals.size());
      }
      const int hub = NewVertex(centre);
      for (int v : portals) AddBranch(v, hub, Line(vertices_[v].pos, centre));
    }
  }

  void Detach(int b) {
    Branch& br = branches_[b];
    br.alive = false;
    for (int v : {br.a, br.b}) {
      auto& list = vertices_[v].branches;
      auto it = std::find(list.begin(), list.end(), b);
      if (it != list.end()) list.erase(it);
    }
  }

  // Joins the two branches meeting at a vertex of degree 2 into one.
  bool Dissolve(int v) {
    if (Degree(v) != 2 || !vertices_[v].doors.empty()) return false;
    const int b1 = vertices_[v].branches[0], b2 = vertices_[v].branches[1];
    if (b1 == b2) return false;
    Branch x = branches_[b1], y = branches_[b2];
    if (x.b != v) {
      std::reverse(x.path.begin(), x.path.end());
      std::swap(x.a, x.b);
    }
    if (y.a != v) {
      std::reverse(y.path.begin(), y.path.end());
      std::swap(y.a, y.b);
    }
    Detach(b1);
    Detach(b2);
    std::vector<Pixel> path = x.path;
    path.insert(path.end(), y.path.begin() + 1, y.path.end());
    vertices_[v].alive = false;
    AddBranch(x.a, y.b, std::move(path));
    return true;
  }

  void Simplify() {
    for (int round = 0; round < 50; ++round) {
      bool changed = false;
      // Spurs of the thinning: branches to a tip of the skeleton itself. A dead end left by cutting
      // one is no spur: cut again and again, a corridor's end would be eaten back between the
      // little spurs into its door frames (the dead ends that lead to no door go later, in
      // PruneDoorless).
      for (size_t b = 0; b < branches_.size(); ++b) {
        Branch& br = branches_[b];
        if (!br.alive) continue;
        const int da = Degree(br.a) == 1 && vertices_[br.a].tip ? 1 : std::max(2, Degree(br.a));
        const int db = Degree(br.b) == 1 && vertices_[br.b].tip ? 1 : std::max(2, Degree(br.b));
        if (br.a == br.b) {
          // A small loop around an obstacle left unfilled.
          if (br.length() < 4.0) {
            Detach(static_cast<int>(b));
            changed = true;
          }
          continue;
        }
        if (da == 1 && db == 1) {
          if (br.length() < o_.spur_length) {
            Detach(static_cast<int>(b));
            changed = true;
          }
          continue;
        }
        // A dead end left by cutting: only a stub shorter than spur_length goes with it.
        const bool stub = (Degree(br.a) == 1 || Degree(br.b) == 1) && br.length() < o_.spur_length;
        if (stub) {
          Detach(static_cast<int>(b));
          changed = true;
          continue;
        }
        if (da == 1 || db == 1) {
          const int junction = da == 1 ? br.b : br.a;
          if (br.length() < o_.spur_length + Clearance(vertices_[junction].pos)) {
            Detach(static_cast<int>(b));
            changed = true;
          }
        }
      }
      // Junctions close together.
      for (size_t b = 0; b < branches_.size(); ++b) {
        Branch& br = branches_[b];
        if (!br.alive || br.a == br.b || Degree(br.a) < 3 || Degree(br.b) < 3) continue;
        const double limit = std::max(o_.junction_merge, std::min(Clearance(vertices_[br.a].pos),
                                                                  Clearance(vertices_[br.b].pos)));
        if (br.length() >= limit) continue;
        const int keep = br.a, gone = br.b;
        Detach(static_cast<int>(b));
        vertices_[keep].pos = (vertices_[keep].pos + vertices_[gone].pos) / 2;
        for (int other : std::vector<int>(vertices_[gone].branches)) {
          Branch& o = branches_[other];
          if (o.a == gone) o.a = keep;
          if (o.b == gone) o.b = keep;
          vertices_[keep].branches.push_back(other);
        }
        vertices_[gone].branches.clear();
        vertices_[gone].alive = false;
        changed = true;
      }
      for (size_t v = 0; v < vertices_.size(); ++v) {
        if (vertices_[v].alive && Dissolve(static_cast<int>(v))) changed = true;
      }
      for (size_t v = 0; v < vertices_.size(); ++v) {
        if (vertices_[v].alive && Degree(static_cast<int>(v)) == 0) vertices_[v].alive = false;
      }
      if (!changed) break;
    }
  }

  // ------------------------------------------------------------------ transitions
  // Splits branch b at path index i; returns the new vertex.
  int Split(int b, size_t i, VertexKind kind) {
    Branch br = branches_[b];
    const int v = static_cast<int>(vertices_.size());
    vertices_.emplace_back();
    vertices_[v].pos = Vec(br.path[i].row, br.path[i].col);
    vertices_[v].kind = kind;
    Detach(b);
    AddBranch(br.a, v, std::vector<Pixel>(br.path.begin(), br.path.begin() + i + 1));
    AddBranch(v, br.b, std::vector<Pixel>(br.path.begin() + i, br.path.end()));
    return v;
  }

  struct Hit {
    int door;
    double t;
  };

  // The skeleton pixel nearest each opening through the corridor's space: hits by branch.
  std::map<int, std::vector<Hit>> FindHits() {
    Grid<int> branch_at(rows_, cols_, -1), index_at(rows_, cols_, -1);
    for (size_t b = 0; b < branches_.size(); ++b) {
      if (!branches_[b].alive) continue;
      const auto& path = branches_[b].path;
      for (size_t i = 0; i < path.size(); ++i) {
        if (branch_at.at(path[i].row, path[i].col) < 0) {
          branch_at.at(path[i].row, path[i].col) = static_cast<int>(b);
          index_at.at(path[i].row, path[i].col) = static_cast<int>(i);
        }
      }
    }
    std::map<int, std::vector<Hit>> hits;
    Grid<uint8_t>& seen = scratch_;
    if (!seen.same_shape(rows_, cols_)) seen = Grid<uint8_t>(rows_, cols_, 0);
    for (size_t k = 0; k < doors_.size(); ++k) {
      const Door& door = doors_[k];
      std::vector<Pixel> touched;
      std::deque<Pixel> queue;
      for (const Pixel& p : door.outside) {
        if (!seen.at(p.row, p.col)) {
          seen.at(p.row, p.col) = 1;
          touched.push_back(p);
          queue.push_back(p);
        }
      }
      Pixel found{-1, -1};
      while (!queue.empty()) {
        const Pixel p = queue.front();
        queue.pop_front();
        if (branch_at.at(p.row, p.col) >= 0) {
          found = p;
          break;
        }
        for (const auto& d : kN4) {
          const int r = p.row + d[0], c = p.col + d[1];
          if (!In(r, c) || seen.at(r, c) || !corridor_.at(r, c)) continue;
          seen.at(r, c) = 1;
          touched.push_back({r, c});
          queue.push_back({r, c});
        }
      }
      for (const Pixel& p : touched) seen.at(p.row, p.col) = 0;
      if (found.row < 0) continue;
      const int b = branch_at.at(found.row, found.col);
      hits[b].push_back({static_cast<int>(k), branches_[b].arc[index_at.at(found.row, found.col)]});
    }
    return hits;
  }

  // What leads to no door is no corridor of the map: dead ends without a door are cut back, and of
  // two branches between the same junctions (around a wall island) without doors the longer goes.
  void PruneDoorless() {
    for (int round = 0; round < 200; ++round) {
      const auto hits = FindHits();
      bool changed = false;
      for (size_t b = 0; b < branches_.size(); ++b) {
        const Branch& br = branches_[b];
        if (!br.alive || hits.count(static_cast<int>(b))) continue;
        if (br.a == br.b || Degree(br.a) == 1 || Degree(br.b) == 1) {
          Detach(static_cast<int>(b));
          changed = true;
        }
      }
      std::map<std::pair<int, int>, int> shortest;
      for (size_t b = 0; b < branches_.size(); ++b) {
        const Branch& br = branches_[b];
        if (!br.alive) continue;
        const auto key = std::make_pair(std::min(br.a, br.b), std::max(br.a, br.b));
        auto it = shortest.find(key);
        if (it == shortest.end()) {
          shortest.emplace(key, static_cast<int>(b));
          continue;
        }
        const int other = it->second;
        const int longer = branches_[other].length() > br.length() ? other : static_cast<int>(b);
        const int kept = longer == other ? static_cast<int>(b) : other;
        if (hits.count(longer)) continue;
        Detach(longer);
        it->second = kept;
        changed = true;
      }
      for (size_t v = 0; v < vertices_.size(); ++v) {
        if (vertices_[v].alive && Dissolve(static_cast<int>(v))) changed = true;
        if (vertices_[v].alive && Degree(static_cast<int>(v)) == 0) vertices_[v].alive = false;
      }
      if (!changed) break;
    }
  }

  void AttachDoors() {
    PruneDoorless();
    auto hits = FindHits();
    for (auto& [b, list] : hits) {
      std::sort(list.begin(), list.end(), [](const Hit& x, const Hit& y) {
        return std::tie(x.t, x.door) < std::tie(y.t, y.door);
      });
      // Doors at either end join that end's vertex; the others cluster along the branch.
      std::vector<std::vector<Hit>> clusters;
      const double length = branches_[b].length();
      // Near a junction or corner the corridor is as wide as its clearance there.
      auto near = [&](int v) {
        return std::max(
            {o_.door_merge, o_.junction_reach * Clearance(vertices_[v].pos), vertices_[v].reach});
      };
      const double near_a = near(branches_[b].a), near_b = near(branches_[b].b);
      for (const Hit& h : list) {
        if (h.t < near_a) {
          Join(h.door, branches_[b].a);
        } else if (length - h.t < near_b) {
          Join(h.door, branches_[b].b);
        } else if (!clusters.empty() && h.t - clusters.back().back().t < o_.door_merge) {
          clusters.back().push_back(h);
        } else {
          clusters.push_back({h});
        }
      }
      // Split from the far end so that earlier path indices stay valid.
      int current = b;
      for (auto it = clusters.rbegin(); it != clusters.rend(); ++it) {
        double t = 0;
        for (const Hit& h : *it) t += h.t;
        t /= it->size();
        const auto& arc = branches_[current].arc;
        const size_t i = std::lower_bound(arc.begin(), arc.end(), t) - arc.begin();
        const size_t at = std::clamp<size_t>(i, 1, arc.size() - 2);
        const int v = Split(current, at, VertexKind::kDoor);
        for (const Hit& h : *it) Join(h.door, v);
        current = static_cast<int>(branches_.size()) - 2;  // the part from a to v
      }
    }
  }
  Grid<uint8_t> scratch_;

  void Join(int door, int vertex) {
    doors_[door].vertex = vertex;
    vertices_[vertex].doors.push_back(door);
  }

  // Position along a branch at arc t (pixels), by the nearest path index.
  Vec At(const Branch& br, double t) const {
    t = std::clamp(t, 0.0, br.length());
    const size_t i = std::min<size_t>(
        std::lower_bound(br.arc.begin(), br.arc.end(), t) - br.arc.begin(), br.path.size() - 1);
    return Vec(br.path[i].row, br.path[i].col);
  }

  // Whether the straight segment between two pixels runs through the corridor mask only.
  bool Visible(const Vec& a, const Vec& b) const {
    const int steps = static_cast<int>(std::ceil((b - a).norm() * 2)) + 1;
    for (int k = 0; k <= steps; ++k) {
      const Vec p = a + (b - a) * (static_cast<double>(k) / steps);
      const int r = static_cast<int>(std::lround(p.x())), c = static_cast<int>(std::lround(p.y()));
      if (!In(r, c) || !corridor_.at(r, c)) return false;
    }
    return true;
  }

  // Douglas-Peucker on path indices [i, j]: the kept indices strictly between them.
  void Simplify(const std::vector<Pixel>& path, size_t i, size_t j, double tolerance,
                std::vector<size_t>& kept) const {
    if (j <= i + 1) return;
    const Vec a(path[i].row, path[i].col), b(path[j].row, path[j].col);
    const Vec ab = b - a;
    const double len = ab.norm();
    double worst = -1;
    size_t at = i;
    for (size_t k = i + 1; k < j; ++k) {
      const Vec p(path[k].row, path[k].col);
      const double d =
          len < 1e-9 ? (p - a).norm() : std::abs(ab.x() * (p - a).y() - ab.y() * (p - a).x()) / len;
      if (d > worst) {
        worst = d;
        at = k;
      }
    }
    // A bend one can see across (within the corridor's walls) is no corner.
    if (worst <= tolerance || Visible(a, b)) return;
    Simplify(path, i, at, tolerance, kept);
    kept.push_back(at);
    Simplify(path, at, j, tolerance, kept);
  }

  // The centre line of a branch as a polygon: within the tolerance of its half-width, or
  // straight where one can see along it. Indices into its path, ends included.
  std::vector<size_t> Polygon(const Branch& br) const {
    std::vector<double> clear;
    for (const Pixel& p : br.path) clear.push_back(area_.clearance.at(p.row, p.col));
    std::nth_element(clear.begin(), clear.begin() + clear.size() / 2, clear.end());
    const double tolerance =
        std::max(o_.corner_tolerance, o_.corner_tolerance_share * clear[clear.size() / 2]) / res_;
    std::vector<size_t> kept{0};
    Simplify(br.path, 0, br.path.size() - 1, tolerance, kept);
    kept.push_back(br.path.size() - 1);
    return kept;
  }

  // The world heading leaving a branch's end (a when at_a) along it: towards the first vertex of
  // its polygon at least heading_reach away (or its other end), so that the centre line's bends
  // towards a door recess or around furniture do not count.
  double EndHeading(const Branch& br, bool at_a) const {
    const std::vector<size_t> kept = Polygon(br);
    const double len = br.length();
    const double reach = std::min(o_.heading_reach, len);
    size_t target = at_a ? kept.back() : kept.front();
    if (at_a) {
      for (size_t k : kept) {
        if (br.arc[k] >= reach) {
          target = k;
          break;
        }
      }
    } else {
      for (auto it = kept.rbegin(); it != kept.rend(); ++it) {
        if (len - br.arc[*it] >= reach) {
          target = *it;
          break;
        }
      }
    }
    const Pixel& from = at_a ? br.path.front() : br.path.back();
    return HeadingOf(Vec(br.path[target].row - from.row, br.path[target].col - from.col));
  }

  void SplitCorners() {
    const double limit = Radians(o_.corner_angle);
    const size_t n = branches_.size();
    for (size_t b = 0; b < n; ++b) {
      if (!branches_[b].alive) continue;
      const Branch br = branches_[b];
      // The centre line's polygon: a bend around furniture stays within its tolerance, a change
      // of corridor does not.
      const std::vector<size_t> kept = Polygon(br);
      auto pos = [&](size_t k) { return Vec(br.path[k].row, br.path[k].col); };
      // Turns at the polygon's inner vertices; those within corner_window of each other add up,
      // so that a corner cut at an angle is one corner and a swerve around furniture none.
      std::vector<size_t> corners;
      // Past a bare dead end there is nothing to turn to.
      const bool dead_end = (Degree(br.a) == 1 && vertices_[br.a].doors.empty()) ||
                            (Degree(br.b) == 1 && vertices_[br.b].doors.empty());
      auto turn_at = [&](size_t g) {
        return WrapAngle(HeadingOf(pos(kept[g + 1]) - pos(kept[g])) -
                         HeadingOf(pos(kept[g]) - pos(kept[g - 1])));
      };
      size_t g = 1;
      while (!dead_end && g + 1 < kept.size()) {
        double turn = turn_at(g);
        size_t first = g, last = g;
        while (last + 2 < kept.size() &&
               br.arc[kept[last + 1]] - br.arc[kept[last]] < o_.corner_window) {
          ++last;
          turn += turn_at(last);
        }
        const double t = (br.arc[kept[first]] + br.arc[kept[last]]) / 2;
        if (std::abs(turn) > limit && t > o_.door_merge && br.length() - t > o_.door_merge) {
          const size_t i = std::lower_bound(br.arc.begin(), br.arc.end(), t) - br.arc.begin();
          corners.push_back(std::clamp<size_t>(i, 1, br.path.size() - 2));
        }
        g = last + 1;
      }
      int current = static_cast<int>(b);
      for (auto it = corners.rbegin(); it != corners.rend(); ++it) {
        Split(current, *it, VertexKind::kCorner);
        current = static_cast<int>(branches_.size()) - 2;
      }
    }
  }

  // ------------------------------------------------------------------ stations and edges
  std::string RegionAt(const Vec& p) const {
    const int r = static_cast<int>(std::lround(p.x())), c = static_cast<int>(std::lround(p.y()));
    if (In(r, c) && label_.at(r, c) >= 0 && kind_[label_.at(r, c)] == Kind::kCorridor) {
      return area_.rooms[label_.at(r, c)].name;
    }
    // The nearest corridor cell's room.
    double best = 1e18;
    std::string name;
    for (int rr = std::max(0, r - 40); rr <= std::min(rows_ - 1, r + 40); ++rr) {
      for (int cc = std::max(0, c - 40); cc <= std::min(cols_ - 1, c + 40); ++cc) {
        const int l = label_.at(rr, cc);
        if (l < 0 || kind_[l] != Kind::kCorridor) continue;
        const double d = std::hypot(rr - r, cc - c);
        if (d < best) {
          best = d;
          name = area_.rooms[l].name;
        }
      }
    }
    return name.empty() ? "hallway" : name;
  }

  // A passable corridor cell near p (p itself when it is one).
  Vec Passable(const Vec& p) const {
    const int r0 = static_cast<int>(std::lround(p.x())), c0 = static_cast<int>(std::lround(p.y()));
    if (In(r0, c0) && passable_.at(r0, c0)) return p;
    const int reach = static_cast<int>(std::lround(1.0 / res_));
    double best = 1e18;
    Vec out = p;
    for (int r = r0 - reach; r <= r0 + reach; ++r) {
      for (int c = c0 - reach; c <= c0 + reach; ++c) {
        if (!In(r, c) || !passable_.at(r, c) || KindAt(r, c) != Kind::kCorridor) continue;
        const double d = std::hypot(r - r0, c - c0);
        if (d < best) {
          best = d;
          out = Vec(r, c);
        }
      }
    }
    return out;
  }

  bool Active(int v) const { return Degree(v) >= 2 || !vertices_[v].doors.empty(); }

  void PlaceStations() {
    const double off = o_.station_offset;
    for (size_t b = 0; b < branches_.size(); ++b) {
      const Branch& br = branches_[b];
      if (!br.alive) continue;
      const bool aa = Active(br.a), ab = Active(br.b);
      const double len = br.length();
      std::vector<double> ts;
      if (aa && ab) {
        if (len >= 2 * off + o_.station_gap) {
          // Long stretches get stations in between, no farther apart than station_spacing.
          const double inner = len - 2 * off;
          const int gaps = std::max(1, static_cast<int>(std::ceil(inner / o_.station_spacing)));
          for (int k = 0; k <= gaps; ++k) ts.push_back(off + inner * k / gaps);
        } else {
          ts = {len / 2};
        }
      } else if (aa) {
        ts = {std::min(off, len / 2)};
      } else if (ab) {
        ts = {len - std::min(off, len / 2)};
      }
      for (double t : ts) {
        Station s;
        s.branch = static_cast<int>(b);
        s.t = t;
        const double h = std::min(0.3, len / 4);
        s.heading = HeadingOf(At(br, t + h) - At(br, t - h));
        s.pos = Passable(At(br, t));
        s.region = RegionAt(s.pos);
        stations_.push_back(s);
      }
    }
  }

  // The station of branch b nearest its end at vertex v (side a when at_a).
  int NearStation(int b, bool at_a) const {
    int best = -1;
    for (size_t i = 0; i < stations_.size(); ++i) {
      if (stations_[i].branch != b) continue;
      if (best < 0 ||
          (at_a ? stations_[i].t < stations_[best].t : stations_[i].t > stations_[best].t)) {
        best = static_cast<int>(i);
      }
    }
    return best;
  }

  TopoBuildResult Emit() {
    struct OutNode {
      std::string name;
      Vec pos;
      std::string kind;
    };
    std::vector<OutNode> nodes;
    struct OutEdge {
      int source, target;
      Behavior behavior;
    };
    std::vector<OutEdge> edges;
    auto behavior_of = [&](double turn, bool into_room) -> std::optional<Behavior> {
      const double a = std::abs(turn);
      if (a > Radians(o_.u_turn_angle)) return std::nullopt;
      if (a <= Radians(o_.straight_angle))
        return into_room ? Behavior::kStraight : Behavior::kCorridorFollow;
      return turn > 0 ? Behavior::kTurnLeft : Behavior::kTurnRight;
    };

    // Rooms with at least one attached door: a room node and a door node per door.
    std::vector<int> room_node(area_.rooms.size(), -1);
    std::map<int, std::vector<int>> doors_of_room;
    for (size_t k = 0; k < doors_.size(); ++k) {
      if (doors_[k].vertex >= 0) doors_of_room[doors_[k].room].push_back(static_cast<int>(k));
    }
    for (size_t r = 0; r < area_.rooms.size(); ++r) {
      const Room& room = area_.rooms[r];
      auto it = doors_of_room.find(static_cast<int>(r));
      if (it == doors_of_room.end()) {
        if (kind_[r] == Kind::kRoom) stats_.rooms_without_door.push_back(room.name);
        continue;
      }
      std::vector<int>& list = it->second;
      // The widest opening is the room's main door; the room node lies behind it.
      const int main = *std::max_element(list.begin(), list.end(), [&](int x, int y) {
        return doors_[x].cells.size() < doors_[y].cells.size();
      });
      const Door& m = doors_[main];
      const Vec dir = PixelDirection(m.inward);
      const double d = o_.room_depth;
      const Vec pos = InsideRoom(m.doorway, dir, m.room, {d, 0.75 * d, 1.25 * d, 0.6 * d, 1.5 * d},
                                 m.node + dir * (0.2 / res_));
      room_node[r] = static_cast<int>(nodes.size());
      nodes.push_back({room.name, pos, "room"});
      ++stats_.rooms_with_node;
      for (size_t i = 0; i < list.size(); ++i) {
        Door& door = doors_[list[i]];
        door.name = room.name + (list.size() == 1 ? "_door" : "_door" + std::to_string(i + 1));
        door.node_index = static_cast<int>(nodes.size());
        nodes.push_back({door.name, door.node, "door"});
        stats_.door_widths_m.push_back(door.width);
        edges.push_back({room_node[r], door.node_index, Behavior::kFindDoor});
        ++stats_.doors;
      }
    }
    // Stations, numbered per corridor room in image order.
    std::vector<int> order(stations_.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int x, int y) {
      const Station &a = stations_[x], &b = stations_[y];
      return std::make_tuple(a.region, a.pos.x(), a.pos.y(), x) <
             std::make_tuple(b.region, b.pos.x(), b.pos.y(), y);
    });
    std::map<std::string, int> count;
    for (int i : order) {
      Station& s = stations_[i];
      const std::string base = s.region + "-" + std::to_string(++count[s.region]);
      for (int forward = 1; forward >= 0; --forward) {
        const double h = forward ? s.heading : WrapAngle(s.heading + kPi);
        // Each of the pair sits a little to the right of its direction, as the authors draw them.
        const Vec pos = s.pos + PixelDirection(h - kPi / 2) * (0.05 / res_);
        (forward ? s.forward : s.backward) = static_cast<int>(nodes.size());
        // The twins' letters are opposite even where the heading lies between two axes.
        const char letter = DirectionLetter(s.heading);
        nodes.push_back({base + (forward ? letter : OppositeDirection(letter)), pos, "corridor"});
      }
    }
    stats_.stations = static_cast<int>(stations_.size());
    // Along each branch: cf between its stations.
    for (size_t b = 0; b < branches_.size(); ++b) {
      if (!branches_[b].alive) continue;
      std::vector<int> on;
      for (size_t i = 0; i < stations_.size(); ++i) {
        if (stations_[i].branch == static_cast<int>(b)) on.push_back(static_cast<int>(i));
      }
      std::sort(on.begin(), on.end(),
                [&](int x, int y) { return stations_[x].t < stations_[y].t; });
      for (size_t i = 0; i + 1 < on.size(); ++i) {
        edges.push_back(
            {stations_[on[i]].forward, stations_[on[i + 1]].forward, Behavior::kCorridorFollow});
        edges.push_back(
            {stations_[on[i + 1]].backward, stations_[on[i]].backward, Behavior::kCorridorFollow});
      }
    }
    // At each transition.
    struct End {
      int station, arrive, depart;
      double in;  // world heading arriving at the vertex
    };
    for (size_t v = 0; v < vertices_.size(); ++v) {
      const Vertex& vx = vertices_[v];
      if (!vx.alive || vx.branches.empty()) continue;
      switch (vx.kind) {
        case VertexKind::kCorner:
          ++stats_.corners;
          break;
        case VertexKind::kDoor:
          break;
        default:
          if (Degree(static_cast<int>(v)) >= 3) ++stats_.junctions;
          if (Degree(static_cast<int>(v)) == 1) ++stats_.dead_ends;
      }
      std::vector<End> ends;
      std::set<int> seen_branch;
      for (int b : vx.branches) {
        const Branch& br = branches_[b];
        // A self-loop has both its ends here.
        std::vector<bool> sides;
        if (br.a == static_cast<int>(v)) sides.push_back(true);
        if (br.b == static_cast<int>(v)) sides.push_back(false);
        if (!seen_branch.insert(b).second) continue;
        for (bool at_a : sides) {
          const int s = NearStation(b, at_a);
          if (s < 0) continue;
          ends.push_back({s, at_a ? stations_[s].backward : stations_[s].forward,
                          at_a ? stations_[s].forward : stations_[s].backward,
                          WrapAngle(EndHeading(br, at_a) + kPi)});
        }
      }
      for (const End& e1 : ends) {
        for (const End& e2 : ends) {
          if (&e1 == &e2 || e1.station == e2.station) continue;
          if (auto bh = behavior_of(WrapAngle(e2.in + kPi - e1.in), false)) {
            edges.push_back({e1.arrive, e2.depart, *bh});
          }
        }
      }
      for (int k : vx.doors) {
        const Door& door = doors_[k];
        if (door.node_index < 0) continue;
        const int room = room_node[door.room];
        const double out = WrapAngle(door.inward + kPi);
        for (const End& e : ends) {
          if (auto bh = behavior_of(WrapAngle(door.inward - e.in), true)) {
            edges.push_back({e.arrive, room, *bh});
          }
          // Not to a station that lies behind the corridor's direction from the door node: a
          // door joined to a junction beyond that station would send the robot back past it.
          const double back = WrapAngle(HeadingOf(stations_[e.station].pos - door.node) - e.in);
          if (std::abs(back) < kPi - Radians(o_.exit_back_angle)) continue;
          if (auto bh = behavior_of(WrapAngle(e.in + kPi - out), false)) {
            edges.push_back({door.node_index, e.depart, *bh});
          }
        }
        // No edge from a door node into the room of another door here (the authors' s straight
        // across a corridor): the robot crossing passes the corridor's stations, which the
        // annotator takes for nodes off the plan; on procedural floors the expert's success fell
        // from 95.5 % to 93-94 % with them (docs/topo.md).
      }
    }
    // One edge per ordered pair (the first made), in a stable order.
    std::sort(edges.begin(), edges.end(), [&](const OutEdge& a, const OutEdge& b) {
      return std::tie(nodes[a.source].name, nodes[a.target].name) <
             std::tie(nodes[b.source].name, nodes[b.target].name);
    });
    edges.erase(std::unique(edges.begin(), edges.end(),
                            [](const OutEdge& a, const OutEdge& b) {
                              return a.source == b.source && a.target == b.target;
                            }),
                edges.end());

    TopoBuildResult result;
    nlohmann::json ovals = nlohmann::json::array(), texts = nlohmann::json::array(),
                   lines = nlohmann::json::array();
    auto round = [](double x) { return std::round(x * 1000.0) / 1000.0; };
    for (size_t i = 0; i < nodes.size(); ++i) {
      const double x = round(nodes[i].pos.y()), y = round(nodes[i].pos.x());
      const std::string tag = "node_" + std::to_string(i);
      const char* colour = nodes[i].kind == "corridor" ? "blue" : "red";
      ovals.push_back(
          {x - 3, y - 3, x + 3, y + 3, {{"tags", tag}, {"outline", colour}, {"fill", colour}}});
      texts.push_back({x, y + 8, {{"text", nodes[i].name}, {"tags", tag}, {"fill", "blue"}}});
    }
    for (size_t j = 0; j < edges.size(); ++j) {
      const OutEdge& e = edges[j];
      const Vec& a = nodes[e.source].pos;
      const Vec& b = nodes[e.target].pos;
      const std::string tags = "edge_" + std::to_string(j) + " node_" + std::to_string(e.source) +
                               " node_" + std::to_string(e.target);
      lines.push_back({round(a.y()),
                       round(a.x()),
                       round(b.y()),
                       round(b.x()),
                       {{"tags", tags}, {"arrow", "last"}, {"fill", "green"}}});
      texts.push_back({round((a.y() + b.y()) / 2),
                       round((a.x() + b.x()) / 2),
                       {{"text", BehaviorName(e.behavior)}, {"tags", tags}, {"fill", "blue"}}});
    }
    result.graph = {{"oval", ovals}, {"text", texts}, {"line", lines}};
    result.stats = stats_;
    return result;
  }
};

}  // namespace

namespace {

struct TopoOptionField {
  const char* name;
  double TopoBuildOptions::*field;
  bool angle;  // degrees, 0-180; else a length or a factor, at least 0
};

constexpr TopoOptionField kTopoOptionFields[] = {
    {"clearance", &TopoBuildOptions::clearance, false},
    {"label_reach", &TopoBuildOptions::label_reach, false},
    {"max_hole_area", &TopoBuildOptions::max_hole_area, false},
    {"spur_length", &TopoBuildOptions::spur_length, false},
    {"junction_merge", &TopoBuildOptions::junction_merge, false},
    {"door_merge", &TopoBuildOptions::door_merge, false},
    {"junction_reach", &TopoBuildOptions::junction_reach, false},
    {"corner_tolerance", &TopoBuildOptions::corner_tolerance, false},
    {"corner_tolerance_share", &TopoBuildOptions::corner_tolerance_share, false},
    {"corner_angle", &TopoBuildOptions::corner_angle, true},
    {"corner_window", &TopoBuildOptions::corner_window, false},
    {"station_offset", &TopoBuildOptions::station_offset, false},
    {"station_gap", &TopoBuildOptions::station_gap, false},
    {"station_spacing", &TopoBuildOptions::station_spacing, false},
    {"heading_reach", &TopoBuildOptions::heading_reach, false},
    {"door_depth", &TopoBuildOptions::door_depth, false},
    {"room_depth", &TopoBuildOptions::room_depth, false},
    {"straight_angle", &TopoBuildOptions::straight_angle, true},
    {"u_turn_angle", &TopoBuildOptions::u_turn_angle, true},
    {"exit_back_angle", &TopoBuildOptions::exit_back_angle, true},
};

}  // namespace

std::vector<std::string> TopoOptionNames() {
  std::vector<std::string> out;
  for (const TopoOptionField& f : kTopoOptionFields) out.push_back(f.name);
  return out;
}

void SetTopoOption(TopoBuildOptions& options, const std::string& name, const std::string& value) {
  const std::string where = name + "=" + value;
  for (const TopoOptionField& f : kTopoOptionFields) {
    if (name != f.name) continue;
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (value.empty() || used != value.size() || !std::isfinite(v))
      throw std::invalid_argument(where + ": " + name + " takes a number");
    if (f.angle && (v < 0 || v > 180))
      throw std::invalid_argument(where + ": " + name + " is an angle of 0 to 180 degrees");
    if (!f.angle && v < 0) throw std::invalid_argument(where + ": " + name + " is at least 0");
    options.*f.field = v;
    return;
  }
  std::string known;
  for (const std::string& n : TopoOptionNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument(where + ": no builder option '" + name + "' (there are " + known +
                              ")");
}

TopoBuildResult BuildTopoMap(const Area& area, const TopoBuildOptions& options) {
  return Builder(area, options).Run();
}

}  // namespace gnbench
