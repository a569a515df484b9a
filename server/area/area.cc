#include "server/area/area.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace gnbench {

Eigen::Vector2d Area::PixelToWorld(double row, double col) const {
  return {col * meta.resolution + meta.origin_x,
          (rows - 1 - row) * meta.resolution + meta.origin_y};
}

Pixel Area::WorldToPixel(const Eigen::Vector2d& w) const {
  const double col = (w.x() - meta.origin_x) / meta.resolution;
  const double row = (rows - 1) - (w.y() - meta.origin_y) / meta.resolution;
  return {static_cast<int>(std::lround(row)), static_cast<int>(std::lround(col))};
}

const Room* Area::RoomAt(const Eigen::Vector2d& world) const {
  const Pixel p = WorldToPixel(world);
  if (!InImage(p)) return nullptr;
  return RoomById(semantic.at(p.row, p.col));
}

const Room* Area::FindRoom(const std::string& room_name) const {
  auto it = room_by_name_.find(room_name);
  return it == room_by_name_.end() ? nullptr : &rooms[it->second];
}

const Room* Area::RoomById(int id) const {
  if (id == 0) return nullptr;
  auto it = room_by_id_.find(id);
  return it == room_by_id_.end() ? nullptr : &rooms[it->second];
}

double Area::ClearanceAt(const Eigen::Vector2d& world) const {
  const Pixel p = WorldToPixel(world);
  if (!InImage(p)) return 0.0;
  return clearance.at(p.row, p.col);
}

Cell Area::CellAt(const Eigen::Vector2d& world) const {
  const Pixel p = WorldToPixel(world);
  if (!InImage(p)) return Cell::kUnknown;
  return obstacles.at(p.row, p.col);
}

void Area::IndexRooms() {
  room_by_id_.clear();
  room_by_name_.clear();
  for (size_t i = 0; i < rooms.size(); ++i) {
    room_by_id_.emplace(rooms[i].id, static_cast<int>(i));
    room_by_name_.emplace(rooms[i].name, static_cast<int>(i));
  }
}

namespace {

// Felzenszwalb and Huttenlocher's 1-D squared distance transform of f (n samples).
void Dt1d(const std::vector<double>& f, std::vector<double>& d, std::vector<int>& v,
          std::vector<double>& z) {
  const int n = static_cast<int>(f.size());
  const double inf = std::numeric_limits<double>::infinity();
  int k = 0;
  v[0] = 0;
  z[0] = -inf;
  z[1] = inf;
  for (int q = 1; q < n; ++q) {
    if (f[q] == inf) continue;
    if (f[v[k]] == inf) {  // no finite parabola yet
      v[k] = q;
      continue;
    }
    double s = ((f[q] + q * q) - (f[v[k]] + v[k] * v[k])) / (2.0 * q - 2.0 * v[k]);
    while (s <= z[k]) {
      --k;
      s = ((f[q] + q * q) - (f[v[k]] + v[k] * v[k])) / (2.0 * q - 2.0 * v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = inf;
  }
  if (f[v[0]] == inf) {
    std::fill(d.begin(), d.end(), inf);
    return;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    d[q] = (q - v[k]) * (q - v[k]) + f[v[k]];
  }
}

}  // namespace

Grid<float> DistanceTransform(const Grid<uint8_t>& obstacle) {
  // Pad by one obstacle cell on every side so the border acts as an obstacle.
  const int R = obstacle.rows + 2, C = obstacle.cols + 2;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> g(static_cast<size_t>(R) * C, inf);
  for (int r = 0; r < R; ++r) {
    for (int c = 0; c < C; ++c) {
      const bool border = r == 0 || c == 0 || r == R - 1 || c == C - 1;
      if (border || obstacle.at(r - 1, c - 1)) g[static_cast<size_t>(r) * C + c] = 0.0;
    }
  }
  const int n = std::max(R, C);
  std::vector<double> f(n), d(n), z(n + 1);
  std::vector<int> v(n);
  for (int c = 0; c < C; ++c) {  // columns
    f.resize(R);
    d.resize(R);
    for (int r = 0; r < R; ++r) f[r] = g[static_cast<size_t>(r) * C + c];
    Dt1d(f, d, v, z);
    for (int r = 0; r < R; ++r) g[static_cast<size_t>(r) * C + c] = d[r];
  }
  f.resize(C);
  d.resize(C);
  for (int r = 0; r < R; ++r) {  // rows
    for (int c = 0; c < C; ++c) f[c] = g[static_cast<size_t>(r) * C + c];
    Dt1d(f, d, v, z);
    for (int c = 0; c < C; ++c) g[static_cast<size_t>(r) * C + c] = d[c];
  }
  Grid<float> out(obstacle.rows, obstacle.cols);
  for (int r = 0; r < obstacle.rows; ++r) {
    for (int c = 0; c < obstacle.cols; ++c) {
      out.at(r, c) = static_cast<float>(std::sqrt(g[static_cast<size_t>(r + 1) * C + c + 1]));
    }
  }
  return out;
}

namespace {

using Corner = std::pair<int, int>;  // (row, col) of a cell's top-left corner

// The 4-connected components of `value` in `mask`: each cell's label (-1 outside) and each
// label's size.
Grid<int> LabelComponents(const Grid<int>& mask, int value, std::vector<int>& sizes) {
  Grid<int> label(mask.rows, mask.cols, -1);
  std::vector<Pixel> stack;
  for (int r = 0; r < mask.rows; ++r) {
    for (int c = 0; c < mask.cols; ++c) {
      if (mask.at(r, c) != value || label.at(r, c) >= 0) continue;
      const int id = static_cast<int>(sizes.size());
      sizes.push_back(0);
      stack.push_back({r, c});
      label.at(r, c) = id;
      while (!stack.empty()) {
        Pixel p = stack.back();
        stack.pop_back();
        ++sizes[id];
        const int dr[4] = {-1, 1, 0, 0}, dc[4] = {0, 0, -1, 1};
        for (int k = 0; k < 4; ++k) {
          const int nr = p.row + dr[k], nc = p.col + dc[k];
          if (mask.contains(nr, nc) && mask.at(nr, nc) == value && label.at(nr, nc) < 0) {
            label.at(nr, nc) = id;
            stack.push_back({nr, nc});
          }
        }
      }
    }
  }
  return label;
}

// Directed boundary edges between corners around the cells of label `best`, with the region on
// the left (counter-clockwise in (col, row) with row down means clockwise on screen; the
// orientation is fixed by the caller).
std::map<Corner, std::vector<Corner>> BoundaryEdges(const Grid<int>& label, int best) {
  auto inside = [&](int r, int c) { return label.contains(r, c) && label.at(r, c) == best; };
  std::map<Corner, std::vector<Corner>> next;
  for (int r = 0; r < label.rows; ++r) {
    for (int c = 0; c < label.cols; ++c) {
      if (!inside(r, c)) continue;
      // corners are (row, col) of the top-left corner of a cell
      if (!inside(r - 1, c)) next[{r, c + 1}].push_back({r, c});          // top, right to left
      if (!inside(r + 1, c)) next[{r + 1, c}].push_back({r + 1, c + 1});  // bottom, left to right
      if (!inside(r, c - 1)) next[{r, c}].push_back({r + 1, c});          // left, top to bottom
      if (!inside(r, c + 1)) next[{r + 1, c + 1}].push_back({r, c + 1});  // right, bottom to top
    }
  }
  return next;
}

// The edges chained into closed loops.
std::vector<std::vector<Corner>> ChainLoops(std::map<Corner, std::vector<Corner>> next) {
  std::vector<std::vector<Corner>> loops;
  while (!next.empty()) {
    auto it = next.begin();
    const Corner start = it->first;
    std::vector<Corner> loop{start};
    Corner cur = start;
    for (;;) {
      auto& outs = next[cur];
      const Corner to = outs.back();
      outs.pop_back();
      if (outs.empty()) next.erase(cur);
      if (to == start) break;
      loop.push_back(to);
      cur = to;
      if (!next.count(cur)) break;  // defensive: open chain
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

double LoopArea(const std::vector<Corner>& l) {
  double a = 0;
  for (size_t i = 0; i < l.size(); ++i) {
    const auto& p = l[i];
    const auto& q = l[(i + 1) % l.size()];
    a += static_cast<double>(p.second) * q.first - static_cast<double>(q.second) * p.first;
  }
  return a / 2;
}

}  // namespace

std::vector<Eigen::Vector2d> TraceOuterBoundary(const Grid<int>& mask, int value) {
  // Label 4-connected components and keep the largest.
  std::vector<int> sizes;
  const Grid<int> label = LabelComponents(mask, value, sizes);
  if (sizes.empty()) return {};
  const int best = static_cast<int>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
  // Chain loops; the outer loop is the one with the largest absolute area.
  const std::vector<std::vector<Corner>> loops = ChainLoops(BoundaryEdges(label, best));
  const auto& outer = *std::max_element(loops.begin(), loops.end(), [&](auto& a, auto& b) {
    return std::abs(LoopArea(a)) < std::abs(LoopArea(b));
  });
  std::vector<Eigen::Vector2d> poly;
  const size_t n = outer.size();
  for (size_t i = 0; i < n; ++i) {
    const auto& a = outer[(i + n - 1) % n];
    const auto& b = outer[i];
    const auto& c = outer[(i + 1) % n];
    const bool collinear =
        (b.first - a.first) * (c.second - b.second) == (b.second - a.second) * (c.first - b.first);
    if (!collinear) poly.emplace_back(b.first, b.second);
  }
  return poly;
}

}  // namespace gnbench
