#include "server/mapcheck/map_repair.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <tuple>

#include "server/area/bundle.h"
#include "server/area/planner.h"
#include "server/area/topo_builder.h"
#include "server/mapcheck/map_edits.h"

namespace gnbench {
namespace {

int Score(const MapCheckReport& r) { return static_cast<int>(r.problems.size()); }

// Problems that share their gap and first blocker are one repair: the first stands for them.
std::vector<const MapProblem*> Clusters(const Area& area, const MapCheckReport& report) {
  std::map<std::pair<int, int>, std::vector<const MapProblem*>> by_key;
  for (const MapProblem& p : report.problems) {
    if (p.kind != ProblemKind::kEdge && p.kind != ProblemKind::kRoute) continue;
    if (p.blockers.empty()) continue;  // walls or the start: no node to edit
    by_key[{GapNode(area, p), p.blockers.front().first}].push_back(&p);
  }
  std::vector<std::vector<const MapProblem*>> groups;
  for (auto& [key, v] : by_key) groups.push_back(std::move(v));
  std::stable_sort(groups.begin(), groups.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  std::vector<const MapProblem*> reps;
  for (const auto& g : groups) reps.push_back(g.front());
  return reps;
}

}  // namespace

namespace {

// Plans and edges with a node this close to an edited node are checked again after the edit:
// the annotator's answer changes only where an edited node is, or was, the nearest one, and
// stations lie at most station_spacing (6 m) apart, so most of a node's territory is within 4 m.
constexpr double kEditReach = 4.0;  // m

bool Near(const Area& area, int node, const std::vector<Eigen::Vector2d>& points) {
  for (const auto& p : points) {
    if ((area.topo.nodes[node].world - p).norm() <= kEditReach) return true;
  }
  return false;
}

bool PlanNear(const Area& area, int s, int g, const std::vector<Eigen::Vector2d>& points) {
  const auto plan = PlanPath(area.topo, s, g);
  if (!plan) return false;
  for (int n : plan->nodes) {
    if (Near(area, n, points)) return true;
  }
  return false;
}

// What a problem is about: an edge's ends, or a pair's room nodes, with its kind under
// kNoNewProblem (an edge's and a pair's apart under either rule).
std::tuple<ProblemKind, int, int> KeyOf(const MapProblem& q, KeepRule keep) {
  if (q.kind == ProblemKind::kEdge) return {q.kind, q.plan[0], q.plan[1]};
  return {keep == KeepRule::kNoNewProblem ? q.kind : ProblemKind::kRoute, q.start_node,
          q.goal_node};
}

// The check again around an edit (the edges and room pairs with a node within kEditReach of the
// edited nodes, before or after): when it finds fewer problems there than `report` lists (and
// none new, as `keep` says), `trial` becomes `area` and `report` is updated there; else both stay.
bool KeepIfFewer(Area& area, Area& trial, const std::vector<int>& nodes,
                 const MapCheckOptions& options, KeepRule keep, MapCheckReport& report) {
  std::vector<Eigen::Vector2d> points;
  for (int n : nodes) {
    points.push_back(area.topo.nodes[n].world);
    points.push_back(trial.topo.nodes[n].world);
  }
  MapCheckOptions local = options;
  local.edge_filter = [&](int u, int v) {
    return Near(trial, u, points) || Near(trial, v, points);
  };
  local.pair_filter = [&](int s, int g, const std::vector<int>& plan) {
    for (int n : plan) {
      if (Near(trial, n, points)) return true;
    }
    return PlanNear(area, s, g, points);
  };
  auto checked = [&](const MapProblem& q) {
    return q.kind == ProblemKind::kEdge ? local.edge_filter(q.plan[0], q.plan[1])
                                        : local.pair_filter(q.start_node, q.goal_node, q.plan);
  };
  std::set<std::pair<int, int>> failing;  // the problems there now, searched first
  std::set<std::tuple<ProblemKind, int, int>> keys;
  for (const MapProblem& q : report.problems) {
    if (!checked(q)) continue;
    const auto key = KeyOf(q, keep);
    keys.insert(key);
    failing.insert({std::get<1>(key), std::get<2>(key)});
  }
  const int before =
      static_cast<int>(std::count_if(report.problems.begin(), report.problems.end(), checked));
  if (before == 0) return false;
  // Only whether fewer are left matters until the edit is kept: the check stops at as many.
  local.stop_at = before;
  local.first = [&](int u, int v) { return failing.count({u, v}) > 0; };
  MapCheckReport after = CheckMap(trial, local);
  if (!after.complete || static_cast<int>(after.problems.size()) >= before) return false;
  if (keep != KeepRule::kFewer) {
    for (const MapProblem& q : after.problems) {
      if (!keys.count(KeyOf(q, keep))) return false;  // it breaks what passed
    }
  }
  std::vector<MapProblem> kept;
  for (MapProblem& q : report.problems) {
    if (!checked(q)) kept.push_back(std::move(q));
  }
  for (MapProblem& q : after.problems) kept.push_back(std::move(q));
  report.problems = std::move(kept);
  area = std::move(trial);
  return true;
}

// The report of the map before DropIsolated as a report of the map after: a node without edges
// annotates no pose and lies on no plan, so the check finds the same problems, with the nodes
// numbered anew (`index`: old to new) and the edges found again by their ends. False when a
// problem names a dropped node or a lost edge (the caller then checks again).
bool Renumber(const TopoMap& after, const std::vector<int>& index, MapCheckReport& report) {
  bool ok = true;
  auto to = [&](int& n) {
    if (n < 0) return;
    n = n < static_cast<int>(index.size()) ? index[n] : -1;
    ok = ok && n >= 0;
  };
  for (MapProblem& p : report.problems) {
    to(p.start_node);
    to(p.goal_node);
    for (int& n : p.plan) to(n);
    for (int& n : p.reached) to(n);
    for (auto& b : p.blockers) to(b.first);
    if (p.kind == ProblemKind::kEdge && ok) {
      p.edge = after.FindEdge(p.plan[0], p.plan[1]);
      ok = p.edge >= 0;
    }
  }
  return ok;
}

}  // namespace

std::vector<std::string> RepairTransits(Area& area, MapCheckReport& report,
                                        const MapCheckOptions& options, KeepRule keep) {
  const TopoMap& t = area.topo;
  std::set<int> drop;  // door nodes
  for (const MapProblem& p : report.problems) {
    if (p.kind != ProblemKind::kTransit) continue;
    for (const std::string& room : p.through) {
      const int keep = HomeDoor(area, room);
      // The doors the plan leaves the room by (door nodes on it) and enters it by (the room's
      // door nearest the node before its room node).
      for (size_t i = 0; i < p.plan.size(); ++i) {
        const Node& node = t.nodes[p.plan[i]];
        int door = -1;
        if (node.kind == NodeKind::kDoor && node.room == room) door = node.index;
        if (node.kind == NodeKind::kRoom && node.room == room && i > 0) {
          door = NearestDoor(area, room, t.nodes[p.plan[i - 1]].world);
        }
        if (door >= 0 && door != keep) drop.insert(door);
      }
    }
  }
  std::vector<std::string> edits;
  // Turning round through a room: a shortcut edge where the plan comes back near where it went
  // in, kept only when it leaves fewer plans through rooms and fewer problems around it.
  const std::vector<MapProblem> transits = report.problems;
  for (const MapProblem& p : transits) {
    if (p.kind != ProblemKind::kTransit) continue;
    Area trial = area;
    std::vector<int> nodes;
    const std::string what = AddShortcut(trial, p, options, &nodes);
    if (what.empty()) continue;
    if (GraphProblems(trial) >= GraphProblems(area)) continue;
    if (!KeepIfFewer(area, trial, nodes, options, keep, report)) continue;
    edits.push_back(what);
  }
  if (!edits.empty()) {
    drop.clear();  // the doors' indices are of the map before; the caller checks again
    return edits;
  }
  for (auto it = drop.rbegin(); it != drop.rend(); ++it) edits.push_back(DropDoor(area, *it));
  std::reverse(edits.begin(), edits.end());
  if (!drop.empty()) SetGraph(area, GraphJsonOf(area.topo), "repair");
  return edits;
}

bool RepairProblem(Area& area, const MapProblem& p, const MapRepairOptions& options,
                   MapCheckReport& report, std::string* edit) {
  const int graph_problems = GraphProblems(area);
  for (const Candidate& c : Candidates(area, p, options)) {
    Area trial = area;
    const std::string what = c.apply(trial);
    if (what.empty()) continue;
    SetGraph(trial, GraphJsonOf(trial.topo), "repair");
    if (GraphProblems(trial) > graph_problems) continue;  // no new plans through rooms
    if (!Passes(trial, p, c.source_after, options.check)) continue;
    if (!KeepIfFewer(area, trial, c.nodes, options.check, options.keep, report)) continue;
    if (edit) *edit = what;
    return true;
  }
  return false;
}

MapRepairResult RepairMap(const Area& given, const MapRepairOptions& options) {
  MapRepairResult result;
  Area area = given;
  result.before = CheckMap(area, options.check);
  MapCheckReport report = result.before;
  // Plans through rooms: shortcuts first, then doors dropped, until none is left or nothing
  // changes.
  for (int pass = 0; pass < 8 && !options.allow_transit && report.Count(ProblemKind::kTransit) > 0;
       ++pass) {
    MapCheckReport current = report;
    const std::vector<std::string> edits =
        RepairTransits(area, current, options.check, options.keep);
    if (edits.empty()) break;
    for (const std::string& e : edits) result.edits.push_back(e);
    report = CheckMap(area, options.check);
  }
  for (int round = 0; round < options.max_rounds && !report.ok(); ++round) {
    Area next = area;
    std::vector<std::string> edits;
    std::set<int> touched;                 // nodes edited this round
    MapCheckReport local_report = report;  // kept up to date around each edit
    for (const MapProblem* p : Clusters(area, report)) {
      if (touched.count(p->blockers.front().first)) continue;
      std::string what;
      if (!RepairProblem(next, *p, options, local_report, &what)) continue;
      touched.insert(p->blockers.front().first);
      edits.push_back(what);
    }
    if (edits.empty()) break;
    MapCheckReport again = CheckMap(next, options.check);
    if (Score(again) >= Score(report) ||
        again.Count(ProblemKind::kTransit) > report.Count(ProblemKind::kTransit))
      break;  // the round's edits do not pay: keep the map before
    area = std::move(next);
    report = std::move(again);
    for (std::string& e : edits) result.edits.push_back(std::move(e));
    ++result.rounds;
  }
  std::vector<int> index;
  const std::vector<std::string> dropped = DropIsolated(area, &index);
  if (!dropped.empty()) {
    for (const std::string& e : dropped) result.edits.push_back(e);
    SetGraph(area, GraphJsonOf(area.topo), "repair");
    if (!Renumber(area.topo, index, report)) report = CheckMap(area, options.check);
  }
  result.after = report;
  result.graph = GraphJsonOf(area.topo);
  return result;
}

}  // namespace gnbench
