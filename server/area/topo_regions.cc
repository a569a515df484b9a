// The topological map builder: the graph joined across corridor rooms and open spaces, and
// simplified.
#include "server/area/topo_builder_state.h"

namespace gnbench::topo {

int Builder::NewVertex(const Vec& pos) {
  vertices_.emplace_back();
  vertices_.back().pos = pos;
  return static_cast<int>(vertices_.size()) - 1;
}

std::vector<Pixel> Builder::Line(const Vec& a, const Vec& b) {
  std::vector<Pixel> path;
  const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm())));
  for (int k = 0; k <= steps; ++k) {
    const Vec p = a + (b - a) * (static_cast<double>(k) / steps);
    const Pixel px{static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y()))};
    if (path.empty() || !(path.back() == px)) path.push_back(px);
  }
  return path;
}

int Builder::VertexAt(int b, size_t i) {
  const Branch& br = branches_[b];
  if (i == 0) return br.a;
  if (i + 1 >= br.path.size()) return br.b;
  return Split(b, i, VertexKind::kJunction);
}

// Corridor rooms whose skeleton has no branch.
void Builder::FindBranchless() {
  std::set<int> with_branch;
  for (const Branch& b : branches_) {
    if (b.alive)
      with_branch.insert(region_.at(b.path[b.path.size() / 2].row, b.path[b.path.size() / 2].col));
  }
  for (size_t i = 0; i < area_.rooms.size(); ++i) {
    if (kind_[i] == Kind::kCorridor && !with_branch.count(static_cast<int>(i)))
      branchless_.insert(static_cast<int>(i));
  }
}

std::vector<Builder::Opening> Builder::FindOpenings() const {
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
  return openings;
}

int Builder::NearestSkeletonVertex(int region, const Pixel& mid) {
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
    if (w != where.end()) return VertexAt(w->second.first, w->second.second);
    for (const auto& d : kN4) {
      const int r = p.row + d[0], c = p.col + d[1];
      if (!In(r, c) || !corridor_.at(r, c) || region_.at(r, c) != region) continue;
      if (visited.insert({r, c}).second) queue.push_back({r, c});
    }
  }
  return -1;
}

void Builder::JoinOpening(const Opening& o, std::map<int, std::vector<int>>& hub_portals) {
  // The opening's middle: its cell nearest its centroid.
  Vec centroid(0, 0);
  for (const Pixel& p : o.cells) centroid += Vec(p.row, p.col);
  centroid /= static_cast<double>(o.cells.size());
  Pixel mid = o.cells[0];
  for (const Pixel& p : o.cells) {
    if ((Vec(p.row, p.col) - centroid).norm() < (Vec(mid.row, mid.col) - centroid).norm()) mid = p;
  }
  int portal_vertex = -1;
  // The nearest skeleton pixel of each room, through that room's cells; a hub's is the
  // opening itself.
  int ends[2] = {-1, -1};
  for (int side = 0; side < 2; ++side) {
    const int region = side == 0 ? o.a : o.b;
    if (IsHub(region)) {
      if (portal_vertex < 0) portal_vertex = NewVertex(Vec(mid.row, mid.col));
      ends[side] = portal_vertex;
      hub_portals[region].push_back(ends[side]);
      continue;
    }
    ends[side] = NearestSkeletonVertex(region, mid);
  }
  if (ends[0] < 0 || ends[1] < 0 || ends[0] == ends[1]) return;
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

// Each hub: straight between two openings; from each to its middle when it has more; from its
// one opening to its clearest cell.
void Builder::CrossHub(int region, std::vector<int>& portals) {
  std::sort(portals.begin(), portals.end());
  portals.erase(std::unique(portals.begin(), portals.end()), portals.end());
  if (portals.size() == 2) {
    AddBranch(portals[0], portals[1], Line(vertices_[portals[0]].pos, vertices_[portals[1]].pos));
    return;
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
    if (best < 0) return;
  } else {
    for (int v : portals) centre += vertices_[v].pos;
    centre /= static_cast<double>(portals.size());
  }
  const int hub = NewVertex(centre);
  for (int v : portals) AddBranch(v, hub, Line(vertices_[v].pos, centre));
}

void Builder::ConnectRegions() {
  FindBranchless();
  std::map<int, std::vector<int>> hub_portals;  // by hub region: vertices at its openings
  for (const Opening& o : FindOpenings()) JoinOpening(o, hub_portals);
  for (auto& [region, portals] : hub_portals) CrossHub(region, portals);
}

void Builder::Detach(int b) {
  Branch& br = branches_[b];
  br.alive = false;
  for (int v : {br.a, br.b}) {
    auto& list = vertices_[v].branches;
    auto it = std::find(list.begin(), list.end(), b);
    if (it != list.end()) list.erase(it);
  }
}

bool Builder::Dissolve(int v) {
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

void Builder::Simplify() {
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

int Builder::Split(int b, size_t i, VertexKind kind) {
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

std::map<int, std::vector<Builder::Hit>> Builder::FindHits() {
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

void Builder::PruneDoorless() {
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

}  // namespace gnbench::topo
