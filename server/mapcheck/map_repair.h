#pragma once
// The builder's repair loop (gnbench-maps topo runs it after BuildTopoMap): it checks the map
// (map_check.h) and edits it until the check passes or no edit helps, and says what it did and
// what it could not repair.
// - A plan through a room that is neither its start nor its goal (not with allow_transit): where
//   it turns round through the room, a drivable shortcut edge that leaves fewer problems around
//   it; else the room keeps the door its room node lies behind (the nearest door node) and the
//   other doors it was passed through by are dropped, with the edges into the room from the
//   stations nearest them.
// - An edge or a route the robot cannot follow: the off-plan node that stops it near the gap (the
//   most frequent blocker there) is moved away from the gap, a door node deeper into its room; or
//   its edges that point the way the robot goes there are dropped; or an edge that cannot be
//   driven from its source is given the blocker as its source. The first edit that lets the
//   problem's own plan through is kept; a round keeps its edits only if the full check then finds
//   fewer problems.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "server/mapcheck/map_check.h"

namespace gnbench {

// When an edit is kept: the check around it finds fewer problems than before (kFewer, --repair
// robust and plain) and, besides, no problem it did not list (kNoNewProblem, --repair strict: no
// edge or room pair fails that passed, no pair's problem changes its kind), or no edge or room pair
// failing that passed (kNoNewFailure, --repair passing: a pair's problem may change its kind, as a
// plan through a room that becomes one the robot cannot follow).
enum class KeepRule { kFewer, kNoNewProblem, kNoNewFailure };

struct MapRepairOptions {
  MapCheckOptions check;
  bool allow_transit = false;        // keep plans through rooms (the user asks for it)
  KeepRule keep = KeepRule::kFewer;  // the default, robust, is the variant the folds chose
  int max_rounds = 4;                // rounds of edits, each followed by a full check
  // How far a blocker is moved away from the gap, tried in turn (m).
  std::vector<double> moves_m = {0.5, 1.0};
  // A moved node keeps at least this clearance (m): the builder's passable cells.
  double min_clearance = 0.2;
};

struct MapRepairResult {
  nlohmann::json graph;            // the repaired map, the authors' json
  MapCheckReport before, after;    // the check of the map given and of the repaired one
  std::vector<std::string> edits;  // what was done, in order, one line each
  int rounds = 0;                  // rounds whose edits were kept
};

// Repairs `area`'s topological map. Deterministic.
MapRepairResult RepairMap(const Area& area, const MapRepairOptions& options = {});

// The first edit of one problem that lets its own plan through and leaves fewer problems within
// 4 m of the edited nodes than `report` (the current check of `area`) lists there (with
// options.keep, none new), applied to
// `area` (its graph replaced) and `report` (updated there); false, and both unchanged, when none
// does. Public for the tests.
bool RepairProblem(Area& area, const MapProblem& problem, const MapRepairOptions& options,
                   MapCheckReport& report, std::string* edit);

// Drops the doors of the transit problems' rooms as above; returns one line per door dropped.
// `report` is the check of `area`, kept up to date around each shortcut.
std::vector<std::string> RepairTransits(Area& area, MapCheckReport& report,
                                        const MapCheckOptions& options,
                                        KeepRule keep = KeepRule::kFewer);

}  // namespace gnbench
