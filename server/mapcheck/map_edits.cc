#include "server/mapcheck/map_edits.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "server/area/bundle.h"
#include "server/area/planner.h"
#include "server/area/topo_builder.h"
#include "server/common/angles.h"

namespace gnbench {
namespace {

Eigen::Vector2d AxisOf(char direction) {
  switch (direction) {
    case 'u':
      return {0, 1};
    case 'd':
      return {0, -1};
    case 'l':
      return {-1, 0};
    case 'r':
      return {1, 0};
  }
  return {0, 0};
}

double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t =
      ab.squaredNorm() < 1e-12 ? 0.0 : std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

void SetWorld(Area& area, int node, const Eigen::Vector2d& w) {
  Node& n = area.topo.nodes[node];
  n.world = w;
  // PixelToWorld inverted without rounding: col = (x - ox) / res, row = H - 1 - (y - oy) / res.
  const double res = area.resolution();
  n.pixel = {(w.x() - area.meta.origin_x) / res,
             area.rows - 1 - (w.y() - area.meta.origin_y) / res};
}

bool Placeable(const Area& area, const Eigen::Vector2d& from, const Eigen::Vector2d& to,
               double clearance) {
  if (!area.InImage(area.WorldToPixel(to))) return false;
  return area.ClearanceAt(to) >= clearance && area.RoomAt(to) == area.RoomAt(from);
}

// The index in the plan of the last node the robot was annotated on (0 when none).
size_t LastReachedIndex(const MapProblem& p) {
  size_t last = 0;
  for (size_t i = 0; i < p.plan.size(); ++i) {
    if (std::find(p.reached.begin(), p.reached.end(), p.plan[i]) != p.reached.end()) last = i;
  }
  return last;
}

int LastReached(const MapProblem& p) { return p.plan[LastReachedIndex(p)]; }

// Moves a corridor node and its twin along their corridor, away from the stretch the robot could
// not pass; a door node towards its room node.
std::string Move(Area& area, const MapProblem& p, int b, double d, double clearance) {
  const TopoMap& t = area.topo;
  const Node& n = t.nodes[b];
  const Eigen::Vector2d last = t.nodes[LastReached(p)].world, gap = t.nodes[GapNode(area, p)].world;
  std::vector<int> nodes = {b};
  Eigen::Vector2d step;
  if (n.kind == NodeKind::kDoor) {
    const int room = t.FindNode(n.room);
    if (room < 0) return "";
    const Eigen::Vector2d to = t.nodes[room].world - n.world;
    if (to.norm() < d + 0.3) return "";  // it would reach its room node
    step = to.normalized() * d;
  } else if (n.kind == NodeKind::kCorridor) {
    Eigen::Vector2d axis = AxisOf(n.direction);
    if (axis.norm() == 0) return "";
    if (SegmentDistance(n.world - axis, last, gap) < SegmentDistance(n.world + axis, last, gap)) {
      axis = -axis;
    }
    step = axis * d;
    if (t.Partner(b) >= 0) nodes.push_back(t.Partner(b));
  } else {
    return "";
  }
  for (int m : nodes) {
    if (!Placeable(area, t.nodes[m].world, t.nodes[m].world + step, clearance)) return "";
  }
  std::string names;
  for (int m : nodes) {
    names += (names.empty() ? "" : " and ") + t.nodes[m].name;
    SetWorld(area, m, t.nodes[m].world + step);
  }
  char line[256];
  std::snprintf(line, sizeof line, "moved %s %.2f m (%+.2f, %+.2f), away from %s -> %s",
                names.c_str(), d, step.x(), step.y(), t.nodes[LastReached(p)].name.c_str(),
                t.nodes[GapNode(area, p)].name.c_str());
  return line;
}

// Drops the edges of b that point the way the robot goes from the last plan node reached to the
// gap (within the annotator's heading tolerance), while b keeps an edge in and an edge out.
std::string DropPointing(Area& area, const MapProblem& p, int b) {
  TopoMap& t = area.topo;
  const Eigen::Vector2d dir = t.nodes[GapNode(area, p)].world - t.nodes[LastReached(p)].world;
  if (dir.norm() < 1e-6) return "";
  const double h = std::atan2(dir.y(), dir.x());
  std::vector<int> drop;
  int in = 0, out = 0;
  for (const Edge& e : t.edges) {
    if (e.source != b && e.target != b) continue;
    if (std::abs(WrapAngle(e.heading - h)) <= NodeAnnotator::kHeadingTolerance) {
      drop.push_back(e.index);
    } else {
      (e.source == b ? out : in) += 1;
    }
  }
  if (drop.empty() || in == 0 || out == 0) return "";
  std::string names;
  for (auto it = drop.rbegin(); it != drop.rend(); ++it) {
    const Edge& e = t.edges[*it];
    names = t.nodes[e.source].name + "->" + t.nodes[e.target].name + (names.empty() ? "" : ", ") +
            names;
    t.edges.erase(t.edges.begin() + *it);
  }
  return "dropped " + names + " (pointing from " + t.nodes[LastReached(p)].name + " to " +
         t.nodes[GapNode(area, p)].name + ")";
}

// A corridor node whose edges all point the way the robot goes, or that the other edits cannot
// move out of the way, loses its edges (the plans keep their rooms: the caller checks).
std::string Isolate(Area& area, int b) {
  TopoMap& t = area.topo;
  if (t.nodes[b].kind != NodeKind::kCorridor) return "";
  const size_t before = t.edges.size();
  t.edges.erase(std::remove_if(t.edges.begin(), t.edges.end(),
                               [b](const Edge& e) { return e.source == b || e.target == b; }),
                t.edges.end());
  if (t.edges.size() == before) return "";
  return "dropped the " + std::to_string(before - t.edges.size()) + " edges of " + t.nodes[b].name;
}

// The edge of an edge problem goes (the plans it carried go another way, or the caller refuses).
std::string DropEdge(Area& area, const MapProblem& p) {
  TopoMap& t = area.topo;
  const int e = t.FindEdge(p.plan[0], p.plan[1]);
  if (e < 0) return "";
  const std::string line = "dropped " + t.nodes[p.plan[0]].name + " -" +
                           BehaviorName(t.edges[e].behavior) + "-> " + t.nodes[p.plan[1]].name +
                           ", which cannot be driven";
  t.edges.erase(t.edges.begin() + e);
  return line;
}

// An edge that cannot be driven from its source starts at the blocker instead, when the source
// leads to the blocker.
std::string Resource(Area& area, const MapProblem& p, int b) {
  TopoMap& t = area.topo;
  const int u = p.plan[0], v = p.plan[1];
  const int e = t.FindEdge(u, v);
  if (e < 0 || b == v || t.FindEdge(u, b) < 0 || t.FindEdge(b, v) >= 0) return "";
  // Only a corridor edge passes to the next station along: u -cf-> b, both of one direction.
  const Node &nu = t.nodes[u], &nb = t.nodes[b];
  if (nu.kind != NodeKind::kCorridor || nb.kind != NodeKind::kCorridor) return "";
  if (nu.direction != nb.direction ||
      t.edges[t.FindEdge(u, b)].behavior != Behavior::kCorridorFollow)
    return "";
  t.edges[e].source = b;
  return "edge " + t.nodes[u].name + " -" + BehaviorName(t.edges[e].behavior) + "-> " +
         t.nodes[v].name + " now starts at " + t.nodes[b].name;
}

}  // namespace

// Adds the edge plan[j] -> plan[k], labelled by the turn from the way the robot arrives at
// plan[j] (its plan edge in) to the corridor node's direction (as the builder labels exits).
std::string AddEdge(Area& area, const std::vector<int>& plan, size_t j, size_t k,
                    const std::string& room) {
  TopoMap& t = area.topo;
  const int q = plan[j], x = plan[k];
  Eigen::Vector2d d = AxisOf(t.nodes[x].direction);
  if (d.norm() == 0) d = t.nodes[x].world - t.nodes[q].world;
  const double out = std::atan2(d.y(), d.x());
  double in = out;
  if (j > 0) {
    const Eigen::Vector2d a = t.nodes[q].world - t.nodes[plan[j - 1]].world;
    in = std::atan2(a.y(), a.x());
  }
  const double turn = WrapAngle(out - in);
  const Behavior b = std::abs(turn) <= Radians(45.0)
                         ? Behavior::kCorridorFollow
                         : (turn > 0 ? Behavior::kTurnLeft : Behavior::kTurnRight);
  Edge e;
  e.source = q;
  e.target = x;
  e.behavior = b;
  e.index = static_cast<int>(t.edges.size());
  t.edges.push_back(e);
  return "added " + t.nodes[q].name + " -" + BehaviorName(b) + "-> " + t.nodes[x].name +
         " (plans turned round through " + room + ")";
}

std::string AddShortcut(Area& area, const MapProblem& p, const MapCheckOptions& options,
                        std::vector<int>* nodes) {
  constexpr double kShortcutReach = 3.0;  // m: about a station's distance either side of a door
  const TopoMap& t = area.topo;
  const auto in_room = [&](size_t i) {
    const Node& n = t.nodes[p.plan[i]];
    return (n.kind == NodeKind::kRoom || n.kind == NodeKind::kDoor) &&
           std::find(p.through.begin(), p.through.end(), n.room) != p.through.end();
  };
  size_t first = p.plan.size(), last = 0;
  for (size_t i = 0; i < p.plan.size(); ++i) {
    if (in_room(i)) {
      first = std::min(first, i);
      last = i;
    }
  }
  if (first >= p.plan.size() || first == 0) return "";
  std::vector<std::tuple<size_t, size_t, size_t>> tries;  // plan nodes skipped (negated), j, k
  for (size_t j = 0; j < first; ++j) {
    for (size_t k = last + 1; k < p.plan.size(); ++k) {
      const Node &q = t.nodes[p.plan[j]], &x = t.nodes[p.plan[k]];
      // Exits start at door nodes (the authors' rule 6), not at room nodes.
      if (q.kind == NodeKind::kRoom || x.kind != NodeKind::kCorridor) continue;
      if (t.FindEdge(q.index, x.index) >= 0) continue;
      if ((q.world - x.world).norm() > kShortcutReach) continue;
      tries.emplace_back(p.plan.size() - (k - j), j, k);
    }
  }
  std::sort(tries.begin(), tries.end());
  for (const auto& [skip, j, k] : tries) {
    Area trial = area;
    const std::string line = AddEdge(trial, p.plan, j, k, p.through.front());
    SetGraph(trial, GraphJsonOf(trial.topo), "repair");
    MapProblem edge;
    edge.kind = ProblemKind::kEdge;
    edge.plan = {p.plan[j], p.plan[k]};
    if (!Passes(trial, edge, -1, options)) continue;  // the shortcut must be drivable itself
    area = std::move(trial);
    if (nodes) *nodes = edge.plan;
    return line;
  }
  return "";
}

int GapNode(const Area&, const MapProblem& p) {
  return p.plan[std::min(LastReachedIndex(p) + 1, p.plan.size() - 1)];
}

int HomeDoor(const Area& area, const std::string& room) {
  const int r = area.topo.FindNode(room);
  return r < 0 ? -1 : NearestDoor(area, room, area.topo.nodes[r].world);
}

int NearestDoor(const Area& area, const std::string& room, const Eigen::Vector2d& w) {
  const TopoMap& t = area.topo;
  int best = -1;
  for (const Node& n : t.nodes) {
    if (n.kind != NodeKind::kDoor || n.room != room) continue;
    if (best < 0 || (n.world - w).norm() < (t.nodes[best].world - w).norm()) best = n.index;
  }
  return best;
}

std::string DropDoor(Area& area, int door) {
  TopoMap& t = area.topo;
  const std::string room = t.nodes[door].room, name = t.nodes[door].name;
  const int r = t.FindNode(room);
  auto nearest_door = [&](const Eigen::Vector2d& w) { return NearestDoor(area, room, w); };
  int entries = 0;
  std::vector<Edge> kept;
  for (const Edge& e : t.edges) {
    if (e.source == door || e.target == door) continue;
    if (e.target == r && t.nodes[e.source].room != room &&
        nearest_door(t.nodes[e.source].world) == door) {
      ++entries;
      continue;
    }
    kept.push_back(e);
  }
  for (Edge& e : kept) {
    if (e.source > door) --e.source;
    if (e.target > door) --e.target;
  }
  t.edges = std::move(kept);
  t.nodes.erase(t.nodes.begin() + door);
  for (size_t i = 0; i < t.nodes.size(); ++i) t.nodes[i].index = static_cast<int>(i);
  t.Index();
  return "dropped " + name + " and " + std::to_string(entries) + " edges into " + room +
         " beside it (plans went through " + room + ")";
}

std::vector<std::string> DropIsolated(Area& area, std::vector<int>* numbers) {
  TopoMap& t = area.topo;
  std::vector<int> index(t.nodes.size(), -1);
  std::vector<Node> kept;
  std::vector<std::string> lines;
  for (const Node& n : t.nodes) {
    if (n.kind == NodeKind::kCorridor && t.in_edges[n.index].empty() &&
        t.out_edges[n.index].empty()) {
      lines.push_back("dropped " + n.name + ", left without edges");
      continue;
    }
    index[n.index] = static_cast<int>(kept.size());
    kept.push_back(n);
  }
  for (Edge& e : t.edges) {
    e.source = index[e.source];
    e.target = index[e.target];
  }
  for (size_t i = 0; i < kept.size(); ++i) kept[i].index = static_cast<int>(i);
  t.nodes = std::move(kept);
  t.Index();
  if (numbers) *numbers = std::move(index);
  return lines;
}

std::vector<Candidate> Candidates(const Area& area, const MapProblem& p,
                                  const MapRepairOptions& o) {
  std::vector<Candidate> out;
  const double clear = o.min_clearance;
  for (size_t i = 0; i < p.blockers.size() && i < 2; ++i) {
    const int b = p.blockers[i].first;
    std::vector<int> pair = {b};
    if (area.topo.Partner(b) >= 0) pair.push_back(area.topo.Partner(b));
    if (p.kind == ProblemKind::kEdge) {
      out.push_back({[&p, b](Area& a) { return Resource(a, p, b); }, b, {b, p.plan[0], p.plan[1]}});
    }
    for (double d : o.moves_m) {
      out.push_back({[&p, b, d, clear](Area& a) { return Move(a, p, b, d, clear); }, -1, pair});
    }
    out.push_back({[&p, b](Area& a) { return DropPointing(a, p, b); }, -1, {b}});
    if (i == 0 && p.kind == ProblemKind::kEdge) {
      out.push_back({[&p](Area& a) { return DropEdge(a, p); }, -2, {p.plan[0], p.plan[1]}});
    }
    out.push_back({[b](Area& a) { return Isolate(a, b); }, -1, {b}});
  }
  return out;
}

bool Passes(const Area& area, const MapProblem& p, int source_after,
            const MapCheckOptions& options) {
  const TopoMap& t = area.topo;
  const NodeAnnotator annotator(area, options.rule);
  PlanConsistentSearch search(area, annotator, options.search);
  Plan plan;
  Pose2 start = p.start;
  if (p.kind == ProblemKind::kEdge) {
    if (source_after == -2) return t.FindEdge(p.plan[0], p.plan[1]) < 0;  // dropped
    const int u = source_after >= 0 ? source_after : p.plan[0], v = p.plan[1];
    const int e = t.FindEdge(u, v);
    if (e < 0) return false;
    plan.nodes = {u, v};
    plan.edges = {e};
    plan.behaviors = {t.edges[e].behavior};
    start = {t.nodes[u].world.x(), t.nodes[u].world.y(), t.edges[e].heading};
  } else {
    const auto planned = PlanPath(t, p.start_node, p.goal_node);
    if (!planned) return false;
    plan = *planned;
    if (!TransitRooms(area, plan.nodes).empty()) return false;  // an edit must not route through
    const Eigen::Vector2d d = t.nodes[plan.nodes[1]].world - Eigen::Vector2d(start.x, start.y);
    start.yaw = d.norm() < 1e-9 ? 0.0 : std::atan2(d.y(), d.x());
  }
  return search.FindWithMargin(plan, start, options.robust).found;
}

}  // namespace gnbench
