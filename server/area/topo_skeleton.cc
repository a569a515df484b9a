// The topological map builder: the corridors' centre lines (thinning) and the graph of their
// branches and vertices.
#include "server/area/topo_builder_state.h"

namespace gnbench::topo {

std::unordered_map<int, int> Builder::RoomIndexOfId() const {
  std::unordered_map<int, int> index_of_id;
  for (size_t i = 0; i < area_.rooms.size(); ++i) index_of_id[area_.rooms[i].id] = i;
  return index_of_id;
}

void Builder::MarkCorridors(const std::unordered_map<int, int>& index_of_id) {
  // The corridors' shape is their walls' (the .mat's full-height occupancy and what the png
  // leaves unknown), not their furniture's: a lounge full of tables is still one corridor.
  Grid<uint8_t> wall(rows_, cols_, 0);
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      wall.at(r, c) = area_.walls.at(r, c) || area_.obstacles.at(r, c) == Cell::kUnknown;
    }
  }
  const Grid<float> wall_distance = DistanceTransform(wall);
  corridor_ = Grid<uint8_t>(rows_, cols_, 0);
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      Kind k = KindAt(r, c);
      if (label_.at(r, c) < 0) {
        auto it = index_of_id.find(area_.semantic.at(r, c));
        if (it != index_of_id.end()) k = kind_[it->second];
      }
      corridor_.at(r, c) = (passable_.at(r, c) && k == Kind::kCorridor) ||
                           (k == Kind::kCorridor && wall_distance.at(r, c) * res_ >= o_.clearance &&
                            (label_.at(r, c) < 0 || KindAt(r, c) == Kind::kCorridor));
    }
  }
}

void Builder::FillHoles() {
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
}

void Builder::AssignRegions(const std::unordered_map<int, int>& index_of_id) {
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
}

void Builder::Thin() {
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

void Builder::Skeleton() {
  const std::unordered_map<int, int> index_of_id = RoomIndexOfId();
  MarkCorridors(index_of_id);
  FillHoles();
  AssignRegions(index_of_id);
  Thin();
}

bool Builder::IsHub(int region) const {
  return region >= 0 &&
         (area_.rooms[region].category == PlaceCategory::kOpenSpace || branchless_.count(region));
}

int Builder::SkeletonDegree(int r, int c) const {
  int n = 0;
  for (const auto& d : kN8) {
    const int rr = r + d[0], cc = c + d[1];
    n += In(rr, cc) && skeleton_.at(rr, cc);
  }
  return n;
}

void Builder::FinishBranch(Branch& b) {
  b.arc.assign(b.path.size(), 0.0);
  for (size_t i = 1; i < b.path.size(); ++i) {
    const double dr = b.path[i].row - b.path[i - 1].row, dc = b.path[i].col - b.path[i - 1].col;
    b.arc[i] = b.arc[i - 1] + std::hypot(dr, dc) * res_;
  }
}

int Builder::AddBranch(int a, int b, std::vector<Pixel> path) {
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

// Vertex pixels: ends and junctions of the skeleton, clustered (8-connected); the vertex of
// each pixel, -1 for none.
Grid<int> Builder::ClusterVertices() {
  Grid<int> vertex_of(rows_, cols_, -1);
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
  return vertex_of;
}

// Follows the skeleton from vertex v's pixel `from` through `first` to the next vertex, and adds
// the branch.
void Builder::TraceBranch(int v, const Pixel& from, const Pixel& first, const Grid<int>& vertex_of,
                          Grid<uint8_t>& visited) {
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
}

void Builder::BuildGraph() {
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      if (skeleton_.at(r, c) && IsHub(region_.at(r, c))) skeleton_.at(r, c) = 0;
    }
  }
  Grid<int> vertex_of = ClusterVertices();
  Grid<uint8_t> visited(rows_, cols_, 0);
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
        if (!visited.at(rr, cc)) TraceBranch(v, {r, c}, {rr, cc}, vertex_of, visited);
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
          TraceBranch(id, {r, c}, {rr, cc}, vertex_of, visited);
          break;
        }
      }
    }
  }
}

}  // namespace gnbench::topo
