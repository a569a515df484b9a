#include "server/area/topo_compare.h"

#include <algorithm>
#include <tuple>

namespace gnbench {

std::string BehaviorSequence(const Plan& plan) {
  std::string out;
  Behavior last = Behavior::kFindDoor;
  bool first = true;
  for (Behavior b : plan.behaviors) {
    if (!first && b == Behavior::kCorridorFollow && last == Behavior::kCorridorFollow) continue;
    if (!first) out += ' ';
    out += BehaviorName(b);
    last = b;
    first = false;
  }
  return out;
}

TopoComparison CompareTopoMaps(const Area& built, const Area& reference,
                               const std::vector<AuthorTask>& tasks, double radius_m) {
  TopoComparison c;
  c.radius_m = radius_m;
  const TopoMap& bt = built.topo;
  const TopoMap& rt = reference.topo;
  // Nodes.
  std::vector<int> match_of_ref(rt.nodes.size(), -1);
  for (NodeKind kind : {NodeKind::kRoom, NodeKind::kDoor, NodeKind::kCorridor}) {
    NodeKindScore s;
    s.kind = NodeKindName(kind);
    std::vector<std::tuple<double, int, int>> pairs;
    for (const Node& r : rt.nodes) {
      if (r.kind != kind) continue;
      ++s.reference;
      for (const Node& b : bt.nodes) {
        if (b.kind != kind || (kind == NodeKind::kCorridor && b.direction != r.direction)) continue;
        const double d = (b.world - r.world).norm();
        if (d <= radius_m) pairs.emplace_back(d, r.index, b.index);
      }
    }
    for (const Node& b : bt.nodes) s.built += b.kind == kind;
    std::sort(pairs.begin(), pairs.end());
    std::vector<bool> used(bt.nodes.size(), false);
    double sum = 0;
    for (const auto& [d, r, b] : pairs) {
      if (match_of_ref[r] >= 0 || used[b]) continue;
      match_of_ref[r] = b;
      used[b] = true;
      ++s.matched;
      sum += d;
    }
    s.mean_distance_m = s.matched ? sum / s.matched : 0.0;
    c.nodes.push_back(s);
  }
  // Edges.
  c.reference_edges = static_cast<int>(rt.edges.size());
  c.built_edges = static_cast<int>(bt.edges.size());
  for (const Edge& e : rt.edges) {
    const int s = match_of_ref[e.source], t = match_of_ref[e.target];
    if (s < 0 || t < 0) continue;
    ++c.comparable_edges;
    const int be = bt.FindEdge(s, t);
    if (be < 0) continue;
    ++c.edges_found;
    c.behaviors_equal += bt.edges[be].behavior == e.behavior;
  }
  // Plans.
  for (const AuthorTask& task : tasks) {
    const ConvertedTask r = ConvertAuthorTask(reference, task);
    if (!r.plan) {
      ++c.tasks_without_reference_plan;
      continue;
    }
    ++c.tasks;
    const ConvertedTask b = ConvertAuthorTask(built, task);
    const std::string rs = BehaviorSequence(*r.plan);
    const std::string bs = b.plan ? BehaviorSequence(*b.plan) : "(no plan)";
    if (!b.plan) ++c.tasks_without_built_plan;
    if (b.plan && rs == bs) {
      ++c.plans_agree;
    } else {
      c.differences.push_back({task.index, task.start_room, task.end_room, rs, bs});
    }
  }
  c.plan_agreement = c.tasks ? static_cast<double>(c.plans_agree) / c.tasks : 0.0;
  return c;
}

nlohmann::json ToJson(const TopoComparison& c) {
  nlohmann::json nodes = nlohmann::json::object();
  for (const NodeKindScore& s : c.nodes) {
    nodes[s.kind] = {{"built", s.built},
                     {"reference", s.reference},
                     {"matched", s.matched},
                     {"mean_distance_m", s.mean_distance_m}};
  }
  nlohmann::json diffs = nlohmann::json::array();
  for (const PlanDifference& d : c.differences) {
    diffs.push_back({{"task", d.task},
                     {"start_room", d.start_room},
                     {"end_room", d.end_room},
                     {"reference", d.reference},
                     {"built", d.built}});
  }
  return {{"radius_m", c.radius_m},
          {"nodes", nodes},
          {"edges",
           {{"reference", c.reference_edges},
            {"built", c.built_edges},
            {"comparable", c.comparable_edges},
            {"found", c.edges_found},
            {"behaviors_equal", c.behaviors_equal}}},
          {"tasks", c.tasks},
          {"tasks_without_reference_plan", c.tasks_without_reference_plan},
          {"tasks_without_built_plan", c.tasks_without_built_plan},
          {"plans_agree", c.plans_agree},
          {"plan_agreement", c.plan_agreement},
          {"differences", diffs}};
}

}  // namespace gnbench
