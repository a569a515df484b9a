#pragma once
// The paper's Fig. 6 for one episode: panels at evenly spaced steps, each the map around the
// robot with the subgraph the GLN scored, every edge an arrow shaded by its probability (pale
// grey for ~0 to dark red for the most probable), the robot (blue, with its heading), the node
// the agent believed it was at (green ring) and the annotator's node (black dot).
#include <vector>

#include "server/area/draw.h"
#include "server/eval/episode.h"
#include "server/nav/graphnav_agent.h"

namespace gnbench {

// `trace` is the agent's recorded localisation of the episode `record` (its trace kept).
// `half_m`: half the side of each panel in metres.
RgbImage PaintLocalization(const Area& area, const EpisodeRecord& record,
                           const std::vector<LocalizationStep>& trace, int panels = 4,
                           double half_m = 5.0, int scale = 3);

}  // namespace gnbench
