#include "server/mapcheck/map_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "server/area/planner.h"

namespace gnbench {
namespace {

// Room cells are sampled on this stride (cells) when choosing starts.
constexpr int kStartStride = 4;

// The rooms a plan may start or end in: with a room node, not named by invalid_rooms.
std::vector<const Room*> PlanRooms(const Area& area) {
  std::vector<const Room*> rooms;
  for (const Room& r : area.rooms) {
    if (r.node < 0) continue;
    if (std::find(area.invalid_rooms.begin(), area.invalid_rooms.end(), r.name) !=
        area.invalid_rooms.end())
      continue;
    rooms.push_back(&r);
  }
  return rooms;
}

Plan TwoNodePlan(const TopoMap& topo, int edge) {
  const Edge& e = topo.edges[edge];
  Plan p;
  p.nodes = {e.source, e.target};
  p.edges = {edge};
  p.behaviors = {e.behavior};
  p.length_m = e.length;
  return p;
}

double YawTowards(const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  const Eigen::Vector2d d = to - from;
  return d.norm() < 1e-9 ? 0.0 : std::atan2(d.y(), d.x());
}

}  // namespace

const char* ProblemKindName(ProblemKind k) {
  switch (k) {
    case ProblemKind::kEdge:
      return "edge";
    case ProblemKind::kRoute:
      return "route";
    case ProblemKind::kNoPlan:
      return "no-plan";
    case ProblemKind::kTransit:
      return "transit";
  }
  return "?";
}

int MapCheckReport::Count(ProblemKind k) const {
  return static_cast<int>(std::count_if(problems.begin(), problems.end(),
                                        [k](const MapProblem& p) { return p.kind == k; }));
}

std::vector<Pose2> RoomStarts(const Area& area, const Room& room, const MapCheckOptions& options) {
  std::vector<Pose2> starts;
  if (room.node < 0 || options.starts_per_room < 1) return starts;
  const Eigen::Vector2d home = area.topo.nodes[room.node].world;
  starts.push_back({home.x(), home.y(), 0.0});
  std::vector<Eigen::Vector2d> cells;
  for (int r = room.bbox_min.row; r <= room.bbox_max.row; r += kStartStride) {
    for (int c = room.bbox_min.col; c <= room.bbox_max.col; c += kStartStride) {
      if (r < 0 || c < 0 || r >= area.rows || c >= area.cols) continue;
      if (area.semantic.at(r, c) != room.id) continue;
      if (area.clearance.at(r, c) < options.start_clearance) continue;
      cells.push_back(area.PixelToWorld(r, c));
    }
  }
  // Farthest-point sampling: each next start is the cell farthest from the starts so far (the
  // first such cell in scan order on a tie).
  std::vector<double> d(cells.size(), std::numeric_limits<double>::infinity());
  while (static_cast<int>(starts.size()) < options.starts_per_room) {
    const Eigen::Vector2d last(starts.back().x, starts.back().y);
    int best = -1;
    for (size_t i = 0; i < cells.size(); ++i) {
      d[i] = std::min(d[i], (cells[i] - last).norm());
      if (best < 0 || d[i] > d[best]) best = static_cast<int>(i);
    }
    if (best < 0 || d[best] < 1.0) break;  // the room is covered within a metre
    starts.push_back({cells[best].x(), cells[best].y(), 0.0});
  }
  return starts;
}

std::vector<std::string> TransitRooms(const Area& area, const std::vector<int>& plan) {
  std::vector<std::string> through;
  if (plan.size() < 3) return through;
  const TopoMap& t = area.topo;
  const std::string& start = t.nodes[plan.front()].room;
  const std::string& goal = t.nodes[plan.back()].room;
  for (size_t i = 1; i + 1 < plan.size(); ++i) {
    const Node& n = t.nodes[plan[i]];
    if (n.kind != NodeKind::kRoom && n.kind != NodeKind::kDoor) continue;
    if (n.room == start || n.room == goal) continue;
    if (std::find(through.begin(), through.end(), n.room) == through.end())
      through.push_back(n.room);
  }
  return through;
}

int GraphProblems(const Area& area) {
  const std::vector<const Room*> rooms = PlanRooms(area);
  int n = 0;
  for (const Room* a : rooms) {
    for (const Room* b : rooms) {
      if (a == b) continue;
      const auto plan = PlanPath(area.topo, a->node, b->node);
      if (!plan || !TransitRooms(area, plan->nodes).empty()) ++n;
    }
  }
  return n;
}

namespace {

// Whether the plan can be followed from `start` as the options ask; `problem` filled when not.
bool Follow(PlanConsistentSearch& search, const MapCheckOptions& o, ProblemKind kind,
            const Plan& plan, const Pose2& start, MapProblem& problem);

MapProblem SearchProblem(ProblemKind kind, const Plan& plan, const Pose2& start,
                         const PathSearchResult& r) {
  MapProblem p;
  p.kind = kind;
  p.start_node = plan.nodes.front();
  p.goal_node = plan.nodes.back();
  p.start = start;
  p.plan = plan.nodes;
  p.reached = r.reached;
  p.blockers = r.blockers;
  return p;
}

bool Follow(PlanConsistentSearch& search, const MapCheckOptions& o, ProblemKind kind,
            const Plan& plan, const Pose2& start, MapProblem& problem) {
  const PathSearchResult r = search.FindWithMargin(plan, start, o.robust);
  if (r.found) return true;
  problem = SearchProblem(kind, plan, start, r);
  problem.plain_path = o.robust && search.FindWithMargin(plan, start, false).found;
  return false;
}

void CheckEdges(const Area& area, PlanConsistentSearch& search, const MapCheckOptions& options,
                MapCheckReport& report) {
  const TopoMap& t = area.topo;
  for (size_t e = 0; e < t.edges.size(); ++e) {
    if (options.edge_filter && !options.edge_filter(t.edges[e].source, t.edges[e].target)) continue;
    const Plan plan = TwoNodePlan(t, static_cast<int>(e));
    const Eigen::Vector2d& from = t.nodes[plan.nodes[0]].world;
    const Pose2 start{from.x(), from.y(), YawTowards(from, t.nodes[plan.nodes[1]].world)};
    ++report.edges_checked;
    MapProblem p;
    if (Follow(search, options, ProblemKind::kEdge, plan, start, p)) continue;
    p.edge = static_cast<int>(e);
    report.problems.push_back(std::move(p));
  }
}

void CheckRoute(const Area& area, PlanConsistentSearch& search, const MapCheckOptions& options,
                const Plan& plan, const std::vector<Pose2>& starts, MapCheckReport& report) {
  const TopoMap& t = area.topo;
  const Eigen::Vector2d& next = t.nodes[plan.nodes[1]].world;
  for (Pose2 start : starts) {
    start.yaw = YawTowards({start.x, start.y}, next);
    MapProblem p;
    if (Follow(search, options, ProblemKind::kRoute, plan, start, p)) continue;
    report.problems.push_back(std::move(p));
    return;  // one problem a pair: the first start that fails
  }
}

}  // namespace

MapCheckReport CheckMap(const Area& area, const MapCheckOptions& options) {
  MapCheckReport report;
  const NodeAnnotator annotator(area, options.rule);
  PathSearchOptions so = options.search;
  so.diagnose = true;
  PlanConsistentSearch search(area, annotator, so);
  if (options.check_edges) CheckEdges(area, search, options, report);
  const std::vector<const Room*> rooms = PlanRooms(area);
  std::vector<std::vector<Pose2>> starts;
  for (const Room* r : rooms) {
    starts.push_back(RoomStarts(area, *r, options));
    report.starts += static_cast<int>(starts.back().size());
  }
  for (size_t i = 0; i < rooms.size(); ++i) {
    for (size_t j = 0; j < rooms.size(); ++j) {
      if (i == j) continue;
      const auto plan = PlanPath(area.topo, rooms[i]->node, rooms[j]->node);
      if (options.pair_filter && !options.pair_filter(rooms[i]->node, rooms[j]->node,
                                                      plan ? plan->nodes : std::vector<int>{}))
        continue;
      ++report.pairs_checked;
      if (!plan) {
        MapProblem p;
        p.kind = ProblemKind::kNoPlan;
        p.start_node = rooms[i]->node;
        p.goal_node = rooms[j]->node;
        report.problems.push_back(std::move(p));
        continue;
      }
      const std::vector<std::string> through = TransitRooms(area, plan->nodes);
      if (!through.empty()) {
        MapProblem p;
        p.kind = ProblemKind::kTransit;
        p.start_node = rooms[i]->node;
        p.goal_node = rooms[j]->node;
        p.plan = plan->nodes;
        p.through = through;
        report.problems.push_back(std::move(p));
      }
      if (options.check_routes) CheckRoute(area, search, options, *plan, starts[i], report);
    }
  }
  return report;
}

}  // namespace gnbench
