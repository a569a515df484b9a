#pragma once
// A picture of an episode for people (GraphNavEnv.render()): the area with its graph and the
// task's plan (DrawArea), the path driven so far, and the robot with its heading.
#include <vector>

#include "server/area/area.h"
#include "server/area/draw.h"
#include "server/area/planner.h"

namespace gnbench::gym {

// The path's colour (the poses so far, joined) and the robot's.
constexpr Rgb kPathColor{0, 200, 200};
constexpr Rgb kRobotColor{255, 60, 0};

// `plan` may be null (no episode yet, or a task without one); `path` may be empty.
RgbImage DrawEpisode(const Area& area, const Plan* plan, const std::vector<Pose2>& path, int scale);

}  // namespace gnbench::gym
