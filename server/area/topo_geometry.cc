// The topological map builder: doors attached to the graph, sight lines, headings, corners.
#include "server/area/topo_builder_state.h"

namespace gnbench::topo {

void Builder::AttachDoors() {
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

void Builder::Join(int door, int vertex) {
  doors_[door].vertex = vertex;
  vertices_[vertex].doors.push_back(door);
}

Vec Builder::At(const Branch& br, double t) const {
  t = std::clamp(t, 0.0, br.length());
  const size_t i = std::min<size_t>(
      std::lower_bound(br.arc.begin(), br.arc.end(), t) - br.arc.begin(), br.path.size() - 1);
  return Vec(br.path[i].row, br.path[i].col);
}

bool Builder::Visible(const Vec& a, const Vec& b) const {
  const int steps = static_cast<int>(std::ceil((b - a).norm() * 2)) + 1;
  for (int k = 0; k <= steps; ++k) {
    const Vec p = a + (b - a) * (static_cast<double>(k) / steps);
    const int r = static_cast<int>(std::lround(p.x())), c = static_cast<int>(std::lround(p.y()));
    if (!In(r, c) || !corridor_.at(r, c)) return false;
  }
  return true;
}

void Builder::Simplify(const std::vector<Pixel>& path, size_t i, size_t j, double tolerance,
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

std::vector<size_t> Builder::Polygon(const Branch& br) const {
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

double Builder::EndHeading(const Branch& br, bool at_a) const {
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

void Builder::SplitCorners() {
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

std::string Builder::RegionAt(const Vec& p) const {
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

Vec Builder::Passable(const Vec& p) const {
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

}  // namespace gnbench::topo
