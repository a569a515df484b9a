#include "server/eval/task_check.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "server/area/tasks.h"
#include "server/common/angles.h"
#include "server/sim/robot.h"

namespace gnbench {
namespace {

// Whether a cell of `room` lies under the robot's footprint at `pose` (a disc of the robot's
// radius): a start on a room's threshold, its centre a few centimetres over the line, is in it.
bool FootprintTouches(const Area& area, const Room& room, const Pose2& pose) {
  const Pixel c = area.WorldToPixel({pose.x, pose.y});
  const int reach = static_cast<int>(std::ceil(RobotSpec::kRadius / area.resolution()));
  for (int r = c.row - reach; r <= c.row + reach; ++r) {
    for (int k = c.col - reach; k <= c.col + reach; ++k) {
      if (!area.InImage({r, k}) || area.semantic.at(r, k) != room.id) continue;
      if ((area.PixelToWorld(r, k) - Eigen::Vector2d(pose.x, pose.y)).norm() <= RobotSpec::kRadius)
        return true;
    }
  }
  return false;
}

// A start in a room without a node of its own belongs to the node nearest it, as the authors'
// tasks are converted (ConvertAuthorTask): their "office_41" start is on a corridor node.
bool OwnsNodelessRoomStart(const Area& area, const Room& room, int node, const Pose2& pose) {
  const std::vector<int> c = EndCandidates(area, room.name, area.WorldToPixel({pose.x, pose.y}));
  return std::find(c.begin(), c.end(), node) != c.end();
}

}  // namespace

double NormalisedYaw(double yaw) { return std::remainder(yaw, 2 * kPi); }

std::string TaskProblem(const Area& area, Sim& sim, const NavTask& task) {
  const ResolvedTask r = ResolveTask(area, task);
  if (!r.error.empty()) return "plan: " + r.error;
  const Node& start = area.topo.nodes[r.start_node];
  const Room* want = area.FindRoom(start.room);
  if (!want) {
    return "start_node: the room of " + start.name + " (" + start.room +
           ") is not in the semantic map of " + area.name + ", so its start cannot be checked";
  }
  const Room* at = area.RoomAt({task.start.x, task.start.y});
  if (at != want && !FootprintTouches(area, *want, task.start) &&
      !(at && at->node < 0 && OwnsNodelessRoomStart(area, *at, r.start_node, task.start))) {
    std::ostringstream where;
    where.precision(10);
    where << "(" << task.start.x << ", " << task.start.y << ")";
    return "start: " + where.str() + " lies " + (at ? "in " + at->name : "outside every room") +
           ", not in " + want->name + ", the room of start_node " + start.name;
  }
  try {
    sim.Reset(task.start);
  } catch (const std::invalid_argument& e) {
    return std::string("start: ") + e.what();
  }
  return "";
}

}  // namespace gnbench
