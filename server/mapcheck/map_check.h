#pragma once
// Whether a topological map can be followed, told without a reference map (gnbench-maps check):
// - edges that cannot be driven without the annotator putting the robot on a node off the plan
//   (the expert's plan-consistent search on the edge's two-node plan, from its source node);
// - room pairs with no plan-consistent route (the same search on the room-to-room plan, from the
//   start room's node and from the other clear points of the room the check samples);
// - plans that pass through a room that is neither their start nor their goal;
// - room pairs with no plan at all.
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "server/area/area.h"
#include "server/eval/annotator.h"
#include "server/expert/lattice_search.h"

namespace gnbench {

struct MapCheckOptions {
  // The annotator of the protocol judged: the authors' (names by prefix), the default.
  RoomRule rule = RoomRule::kNamePrefix;
  PathSearchOptions search;
  // Starts tried in each start room: its room node, then clear points of the room farthest from
  // the starts already chosen (the authors' tasks start anywhere clear in the room).
  int starts_per_room = 3;
  // Clearance of a sampled start (m): the robot's radius and a margin.
  double start_clearance = 0.3;
  // Whether a path must keep the plan with the expert's heading and lateral margins (what the
  // expert needs to track it without deviating); else any plan-consistent path passes (what
  // decides the protocol ceiling).
  bool robust = true;
  bool check_edges = true;
  bool check_routes = true;
  // When set, only the edges (source, target) and room pairs (start node, goal node, its plan)
  // they accept are checked (the repair loop's check around an edit).
  std::function<bool(int, int)> edge_filter;
  std::function<bool(int, int, const std::vector<int>&)> pair_filter;
  // Searches run on this many threads (each with its own search caches); the report is the same
  // for any number.
  int threads = 1;
  // When above 0, the check stops once it has found this many problems and the report says
  // complete = false (the repair's check around an edit, which only asks whether fewer problems
  // are left than before). The edges (source, target) and room pairs (start node, goal node) that
  // `first` accepts are searched before the others, so that a check that will stop stops early.
  int stop_at = 0;
  std::function<bool(int, int)> first;
};

enum class ProblemKind {
  kEdge,     // an edge that cannot be driven on its own plan
  kRoute,    // a room pair whose plan the robot cannot follow from one of the starts
  kNoPlan,   // a room pair with no plan in the graph
  kTransit,  // a plan through a room that is neither its start nor its goal
};
const char* ProblemKindName(ProblemKind k);

struct MapProblem {
  ProblemKind kind = ProblemKind::kEdge;
  int edge = -1;                        // kEdge
  int start_node = -1, goal_node = -1;  // the plan's ends (every kind)
  Pose2 start;                          // the pose the search started from (kEdge, kRoute)
  std::vector<int> plan;                // plan nodes (kEdge, kRoute, kTransit)
  std::vector<int> reached;  // plan nodes the robot could be annotated on (kEdge, kRoute)
  std::vector<std::pair<int, int>> blockers;  // off-plan nodes that stopped it, how often
  std::vector<std::string> through;           // rooms passed through (kTransit)
  bool plain_path = false;                    // robust check: a path without the margins exists
};

struct MapCheckReport {
  int edges_checked = 0;
  int pairs_checked = 0;
  int starts = 0;  // starts sampled over all rooms
  // False when the check stopped at options.stop_at problems: then only their number is defined
  // (at least stop_at), not which they are.
  bool complete = true;
  std::vector<MapProblem> problems;
  int Count(ProblemKind k) const;
  bool ok() const { return problems.empty(); }
};

// The start poses the check uses in a room (the room node first); empty for a room with no node.
std::vector<Pose2> RoomStarts(const Area& area, const Room& room, const MapCheckOptions& options);

// Checks every edge, then every ordered pair of rooms with a node; the problems in that order.
// Deterministic for any number of threads.
MapCheckReport CheckMap(const Area& area, const MapCheckOptions& options = {});

// The room pairs whose plan passes through another room, or that have no plan: the check's
// graph-only part, without the search.
int GraphProblems(const Area& area);

// The rooms other than the plan's start and goal rooms whose room or door nodes the plan passes.
std::vector<std::string> TransitRooms(const Area& area, const std::vector<int>& plan);

}  // namespace gnbench
