#include "server/mapcheck/map_check.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <thread>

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

// Whether the plan can be followed from `start` as the options ask; `problem` filled when not.
bool Follow(PlanConsistentSearch& search, const MapCheckOptions& o, ProblemKind kind,
            const Plan& plan, const Pose2& start, MapProblem& problem) {
  const PathSearchResult r = search.FindWithMargin(plan, start, o.robust);
  if (r.found) return true;
  problem = SearchProblem(kind, plan, start, r);
  problem.plain_path = o.robust && search.FindWithMargin(plan, start, false).found;
  return false;
}

// One unit of the check: an edge driven on its own, or a room pair's plan followed from the
// start room's starts (its graph-only problems, no plan or a transit, found when it is listed).
struct CheckItem {
  int edge = -1;  // an edge, or a room pair (edge < 0):
  int room = -1;  // the start room's index among the plan rooms
  std::optional<Plan> plan;
  std::vector<MapProblem> graph;
  int u = -1, v = -1;  // the edge's ends or the pair's room nodes (options.first)
};

std::optional<MapProblem> SearchItem(const Area& area, PlanConsistentSearch& search,
                                     const MapCheckOptions& o, const CheckItem& item,
                                     const std::vector<std::vector<Pose2>>& starts) {
  const TopoMap& t = area.topo;
  MapProblem p;
  if (item.edge >= 0) {
    const Plan plan = TwoNodePlan(t, item.edge);
    const Eigen::Vector2d& from = t.nodes[plan.nodes[0]].world;
    const Pose2 start{from.x(), from.y(), YawTowards(from, t.nodes[plan.nodes[1]].world)};
    if (Follow(search, o, ProblemKind::kEdge, plan, start, p)) return std::nullopt;
    p.edge = item.edge;
    return p;
  }
  const Eigen::Vector2d& next = t.nodes[item.plan->nodes[1]].world;
  for (Pose2 start : starts[item.room]) {
    start.yaw = YawTowards({start.x, start.y}, next);
    if (!Follow(search, o, ProblemKind::kRoute, *item.plan, start, p)) return p;  // the first
  }
  return std::nullopt;
}

std::vector<CheckItem> ListItems(const Area& area, const MapCheckOptions& options,
                                 const std::vector<const Room*>& rooms, MapCheckReport& report) {
  const TopoMap& t = area.topo;
  std::vector<CheckItem> items;
  for (size_t e = 0; options.check_edges && e < t.edges.size(); ++e) {
    if (options.edge_filter && !options.edge_filter(t.edges[e].source, t.edges[e].target)) continue;
    ++report.edges_checked;
    CheckItem item;
    item.edge = static_cast<int>(e);
    item.u = t.edges[e].source;
    item.v = t.edges[e].target;
    items.push_back(std::move(item));
  }
  for (size_t i = 0; i < rooms.size(); ++i) {
    for (size_t j = 0; j < rooms.size(); ++j) {
      if (i == j) continue;
      CheckItem item;
      item.room = static_cast<int>(i);
      item.u = rooms[i]->node;
      item.v = rooms[j]->node;
      item.plan = PlanPath(t, item.u, item.v);
      if (options.pair_filter &&
          !options.pair_filter(item.u, item.v, item.plan ? item.plan->nodes : std::vector<int>{}))
        continue;
      ++report.pairs_checked;
      MapProblem p;
      p.start_node = item.u;
      p.goal_node = item.v;
      if (!item.plan) {
        p.kind = ProblemKind::kNoPlan;
        item.graph.push_back(std::move(p));
      } else if (auto through = TransitRooms(area, item.plan->nodes); !through.empty()) {
        p.kind = ProblemKind::kTransit;
        p.plan = item.plan->nodes;
        p.through = std::move(through);
        item.graph.push_back(std::move(p));
      }
      items.push_back(std::move(item));
    }
  }
  return items;
}

// Searches the items (those options.first accepts first) on options.threads threads into
// `found`, one entry per item; false when it stopped at options.stop_at problems.
bool SearchItems(const Area& area, const MapCheckOptions& o, const std::vector<CheckItem>& items,
                 const std::vector<std::vector<Pose2>>& starts, int graph_problems,
                 std::vector<std::optional<MapProblem>>& found) {
  std::vector<int> order;
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t i = 0; i < items.size(); ++i) {
      const CheckItem& it = items[i];
      if (it.edge < 0 && (!it.plan || !o.check_routes)) continue;
      const bool early = o.first && o.first(it.u, it.v);
      if (early == (pass == 0)) order.push_back(static_cast<int>(i));
    }
  }
  found.assign(items.size(), std::nullopt);
  const NodeAnnotator annotator(area, o.rule);
  std::atomic<size_t> next{0};
  std::atomic<int> problems{graph_problems};
  std::atomic<bool> stop{o.stop_at > 0 && graph_problems >= o.stop_at};
  auto work = [&] {
    PathSearchOptions so = o.search;
    so.diagnose = true;
    PlanConsistentSearch search(area, annotator, so);
    while (!stop.load()) {
      const size_t k = next.fetch_add(1);
      if (k >= order.size()) return;
      const CheckItem& it = items[order[k]];
      found[order[k]] = SearchItem(area, search, o, it, starts);
      if (found[order[k]] && o.stop_at > 0 && problems.fetch_add(1) + 1 >= o.stop_at) stop = true;
    }
  };
  const int n = std::clamp(static_cast<int>(order.size()), 1, std::max(1, o.threads));
  if (n == 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    for (int i = 0; i < n; ++i) pool.emplace_back(work);
    for (std::thread& th : pool) th.join();
  }
  return !stop.load();
}

}  // namespace

MapCheckReport CheckMap(const Area& area, const MapCheckOptions& options) {
  MapCheckReport report;
  const std::vector<const Room*> rooms = PlanRooms(area);
  std::vector<std::vector<Pose2>> starts;
  for (const Room* r : rooms) {
    starts.push_back(RoomStarts(area, *r, options));
    report.starts += static_cast<int>(starts.back().size());
  }
  std::vector<CheckItem> items = ListItems(area, options, rooms, report);
  int graph_problems = 0;
  for (const CheckItem& it : items) graph_problems += static_cast<int>(it.graph.size());
  std::vector<std::optional<MapProblem>> found;
  report.complete = SearchItems(area, options, items, starts, graph_problems, found);
  for (size_t i = 0; i < items.size(); ++i) {
    for (MapProblem& p : items[i].graph) report.problems.push_back(std::move(p));
    if (found[i]) report.problems.push_back(std::move(*found[i]));
  }
  return report;
}

}  // namespace gnbench
