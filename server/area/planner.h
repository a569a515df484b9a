#pragma once
// Shortest plans in the topological map (fewest edges), as the authors plan.
#include <optional>
#include <vector>

#include "server/area/topo_map.h"

namespace gnbench {

struct Plan {
  std::vector<int> nodes;           // start ... goal
  std::vector<int> edges;           // nodes.size() - 1 edges
  std::vector<Behavior> behaviors;  // one per edge
  double length_m = 0.0;            // sum of edge lengths (straight segments between nodes)
};

// Fewest-edge plan from `start` to `goal`, or nullopt when the goal is unreachable.
// Tie-break: among shortest plans, the one whose node names, compared step by step from the
// start, are smallest (so a plan does not depend on the order of the graph file).
std::optional<Plan> PlanPath(const TopoMap& topo, int start, int goal);

// Number of edges of the shortest plan from every node to `goal` (-1 when unreachable).
std::vector<int> HopsToGoal(const TopoMap& topo, int goal);

}  // namespace gnbench
