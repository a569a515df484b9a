#pragma once
// The repair loop's edits of a topological map (internal to server/mapcheck): each works on
// area.topo's node and edge lists; the caller re-reads the graph (SetGraph of GraphJsonOf) after.
#include <functional>
#include <string>
#include <vector>

#include "server/mapcheck/map_repair.h"

namespace gnbench {

// The plan node after the last one the robot was annotated on (the goal when it reached none
// after the start): where the plan could not be followed.
int GapNode(const Area& area, const MapProblem& problem);
// Of a room's door nodes, the one nearest its room node (the door it lies behind); -1 when none.
int HomeDoor(const Area& area, const std::string& room);
// A transit that turns back through a room (in and out by the same door, as a robot turns round
// where the corridor has no U-turn edge): an edge from a door or corridor node of the plan before
// the room to a corridor node after it, at most 3 m apart, labelled by its turn: of those the
// search can drive on their own, the one that skips most of the plan; `area`'s graph is replaced.
// Returns what it added, empty when none fits.
// `nodes` gets the new edge's two ends.
std::string AddShortcut(Area& area, const MapProblem& transit, const MapCheckOptions& options,
                        std::vector<int>* nodes);

// The room's door node nearest a point; -1 when it has none.
int NearestDoor(const Area& area, const std::string& room, const Eigen::Vector2d& w);
// Removes a door node, its edges and the edges into its room from the stations nearer to it than
// to any other door of the room. Returns what it did.
std::string DropDoor(Area& area, int door);

// Drops the corridor nodes left without edges (the last step of the repair); `index` (when given)
// gets each old node's new number, -1 for a dropped one.
std::vector<std::string> DropIsolated(Area& area, std::vector<int>* index = nullptr);

struct Candidate {
  std::function<std::string(Area&)> apply;  // the edit's line, empty when it does not apply
  int source_after = -1;   // an edge problem's new source; -1: its own; -2: the edge is dropped
  std::vector<int> nodes;  // the nodes it edits
};
// The edits tried for a problem, in order.
std::vector<Candidate> Candidates(const Area& area, const MapProblem& problem,
                                  const MapRepairOptions& options);
// Whether the problem's plan (re-planned on the edited map for a route) can now be followed from
// its start.
bool Passes(const Area& area, const MapProblem& problem, int source_after,
            const MapCheckOptions& options);

}  // namespace gnbench
