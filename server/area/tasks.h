#pragma once
// The authors' evaluation tasks (area_X_tasks.json) and their conversion into navigation plans.
#include <optional>
#include <string>
#include <vector>

#include "server/area/area.h"
#include "server/area/planner.h"
#include "server/common/angles.h"

namespace gnbench {

struct AuthorTask {
  int index = 0;
  std::string start_room;
  std::string end_room;
  Pixel start_px;
  Pixel end_px;
  double start_orientation = 0.0;  // radians, world frame
};

// Reads a tasks json. Throws BundleError naming the file and the task field on any defect.
std::vector<AuthorTask> LoadAuthorTasks(const std::string& path);

struct ConvertedTask {
  AuthorTask source;
  Pose2 start_pose;  // at start_px, heading start_orientation wrapped to (-pi, pi]
  int start_node = -1;
  int goal_node = -1;
  std::optional<Plan> plan;  // nullopt when the goal cannot be reached from the start
  std::string error;         // non-empty when the task could not be converted at all
};

// The authors' conversion (maps README, "Tasks json"): a room's own node when it has one, else
// the node nearest the pixel, a door node replaced by its room node, and of a corridor pair the
// twin giving the shorter plan; then the fewest-edge plan.
ConvertedTask ConvertAuthorTask(const Area& area, const AuthorTask& task);

// The nodes a task end in `room` at pixel `px` may be, by that conversion: the room's own node,
// else the node nearest `px` (a door node replaced by its room node, a corridor node with its
// twin). Empty when the area has no nodes.
std::vector<int> EndCandidates(const Area& area, const std::string& room, const Pixel& px);

}  // namespace gnbench
