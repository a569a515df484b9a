#pragma once
// How a map check's problems are told: a line each, json, and a picture each.
#include <nlohmann/json.hpp>
#include <string>

#include "server/area/image_io.h"
#include "server/mapcheck/map_check.h"

namespace gnbench {

// One line: the kind, the plan's ends or the edge, the nodes reached and the blockers by name.
std::string DescribeProblem(const Area& area, const MapProblem& problem);

// {"kind", "start", "goal", "edge", "start_pose", "plan", "reached", "blockers", "through"}, names.
nlohmann::json ProblemJson(const Area& area, const MapProblem& problem);
// {"ok", "edges_checked", "pairs_checked", "starts", "counts": {kind: n}, "problems": [...]}.
nlohmann::json CheckReportJson(const Area& area, const MapCheckReport& report);

// The area with its graph, the problem's plan drawn over it, the start pose (a black arrow), the
// plan nodes reached (green discs), the other plan nodes (grey) and the blockers (red discs).
RgbImage DrawProblem(const Area& area, const MapProblem& problem, int scale = 2);

}  // namespace gnbench
