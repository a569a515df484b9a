#pragma once
// Scores a topological map against another of the same area (a built one against the authors'):
// nodes matched by kind within a radius, the behaviours of the edges between matched nodes, and
// the share of tasks whose room-to-room plan has the same behaviour sequence on both.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "server/area/area.h"
#include "server/area/planner.h"
#include "server/area/tasks.h"

namespace gnbench {

// A plan's behaviours, consecutive cf merged into one: "fd tr cf tl".
std::string BehaviorSequence(const Plan& plan);

struct NodeKindScore {
  std::string kind;  // "room", "door", "corridor"
  int built = 0, reference = 0, matched = 0;
  double mean_distance_m = 0.0;  // of the matched pairs
};

struct PlanDifference {
  int task = 0;
  std::string start_room, end_room;
  std::string reference, built;  // behaviour sequences; "(no plan)" when there is none
};

struct TopoComparison {
  double radius_m = 1.0;
  std::vector<NodeKindScore> nodes;
  int reference_edges = 0, built_edges = 0;
  int comparable_edges = 0;  // reference edges whose two ends are matched
  int edges_found = 0;       // of those, with a built edge between the matched nodes
  int behaviors_equal = 0;   // of those, with the same behaviour
  int tasks = 0;             // tasks with a reference plan
  int tasks_without_reference_plan = 0;
  int tasks_without_built_plan = 0;
  int plans_agree = 0;
  double plan_agreement = 0.0;  // plans_agree / tasks
  std::vector<PlanDifference> differences;
};

// Nodes are matched one to one, nearest pairs first, within `radius_m`, by kind (room, door,
// corridor) and, for corridor nodes, direction letter.
TopoComparison CompareTopoMaps(const Area& built, const Area& reference,
                               const std::vector<AuthorTask>& tasks, double radius_m = 1.0);

nlohmann::json ToJson(const TopoComparison& c);

}  // namespace gnbench
