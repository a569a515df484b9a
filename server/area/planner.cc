#include "server/area/planner.h"

#include <deque>

namespace gnbench {

std::vector<int> HopsToGoal(const TopoMap& topo, int goal) {
  std::vector<int> hops(topo.nodes.size(), -1);
  std::deque<int> queue{goal};
  hops[goal] = 0;
  while (!queue.empty()) {
    const int n = queue.front();
    queue.pop_front();
    for (int e : topo.in_edges[n]) {
      const int s = topo.edges[e].source;
      if (hops[s] < 0) {
        hops[s] = hops[n] + 1;
        queue.push_back(s);
      }
    }
  }
  return hops;
}

std::optional<Plan> PlanPath(const TopoMap& topo, int start, int goal) {
  const std::vector<int> hops = HopsToGoal(topo, goal);
  if (hops[start] < 0) return std::nullopt;
  Plan plan;
  plan.nodes.push_back(start);
  int cur = start;
  while (cur != goal) {
    int best = -1;
    for (int e : topo.out_edges[cur]) {
      const Edge& edge = topo.edges[e];
      if (hops[edge.target] != hops[cur] - 1) continue;
      if (best < 0) {
        best = e;
        continue;
      }
      const Edge& b = topo.edges[best];
      const std::string& name = topo.nodes[edge.target].name;
      const std::string& best_name = topo.nodes[b.target].name;
      if (name < best_name || (name == best_name && edge.label < b.label)) best = e;
    }
    const Edge& edge = topo.edges[best];
    plan.edges.push_back(best);
    plan.behaviors.push_back(edge.behavior);
    plan.length_m += edge.length;
    cur = edge.target;
    plan.nodes.push_back(cur);
  }
  return plan;
}

}  // namespace gnbench
