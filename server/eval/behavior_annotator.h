#pragma once
// Behaviour labels of a recorded trajectory by the paper's heuristics (supplement, "Behavior
// Detection"): turns and straights at room transitions, find door until the robot first leaves
// a room for a hallway, corridor follow for the rest in hallways and open spaces.
#include <vector>

#include "server/area/area.h"
#include "server/common/angles.h"

namespace gnbench {

struct BehaviorAnnotationOptions {
  double turn_angle = Radians(40.0);  // a turn rotates more than this
  double radius = 2.0;                // metres around a transition point checked and labelled
};

// One label per pose: a Behavior as int, or -1 where no rule applies.
std::vector<int> AnnotateBehaviors(const Area& area, const std::vector<Pose2>& poses,
                                   const BehaviorAnnotationOptions& options = {});

}  // namespace gnbench
