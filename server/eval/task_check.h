#pragma once
// Whether a task can be run as given, decided before any episode starts: a task the judge cannot
// run is a defect of the task list, refused when the list is submitted, never an episode left out
// of a score.
#include <string>

#include "server/eval/task.h"
#include "server/sim/sim.h"

namespace gnbench {

// "" when `task` can run in `area`; else why not, naming the field ("plan", "start", "start.yaw").
// Checks that its plan resolves (ResolveTask), that its start pose is finite, lies in the start
// node's room by the .mat's semantic layer, and leaves the robot clear of every obstacle by the
// simulator's own contact test (`sim` must be a simulator of `area`'s scene; it is reset).
std::string TaskProblem(const Area& area, Sim& sim, const NavTask& task);

// `yaw` in [-pi, pi] (an exact remainder, so any finite angle has one normalised value).
double NormalisedYaw(double yaw);

}  // namespace gnbench
