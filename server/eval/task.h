#pragma once
// Navigation tasks: the authors' suites, seeded random tasks, and task lists as data (JSON).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "server/area/area.h"
#include "server/area/planner.h"

namespace gnbench {

// Difficulty by the number of plan nodes (the paper): I 1-10, II 11-20, III more than 20.
enum class Difficulty { kI = 0, kII = 1, kIII = 2 };
const char* DifficultyName(Difficulty d);
Difficulty DifficultyOf(int plan_nodes);

struct NavTask {
  int id = 0;  // index in its list
  std::string area;
  Pose2 start;
  std::string start_node, goal_node;  // node names
  std::vector<std::string> plan;      // node names, start ... goal
  std::string source;                 // "authors:area_3_tasks.json#12", "random:seed=7#3", "file"
  std::string error;  // non-empty: the task could not be converted (reported, not run)
};

// Resolves a task against its area: node indices and the plan's edges. Empty error when valid.
struct ResolvedTask {
  const NavTask* task = nullptr;
  int start_node = -1, goal_node = -1;
  Plan plan;
  std::string error;
};
ResolvedTask ResolveTask(const Area& area, const NavTask& task);

Difficulty TaskDifficulty(const NavTask& t);

// The authors' suite: area_X_tasks.json converted as the maps README says. Tasks without a plan
// are kept with an empty plan, tasks that cannot be converted (a pixel off the image) with their
// error: both are reported, not run. A malformed file throws BundleError.
std::vector<NavTask> AuthorsTasks(const Area& area, const std::string& tasks_json);

// Where a random task's start pose lies: on the start room's node (kNode), or on a uniformly drawn
// cell of the start room with at least `start_clearance` to the nearest obstacle (kRoom), which is
// how the authors' tasks are placed (their starts lie 1.2 to 2.8 m from the door, median per area,
// and all but one of 400 have at least 0.30 m of clearance).
enum class StartPlacement { kNode, kRoom };
const char* StartPlacementName(StartPlacement p);
// Inverse of StartPlacementName ("node", "room"); throws std::invalid_argument naming `field`.
StartPlacement StartPlacementFromName(const std::string& name, const std::string& field);

struct RandomTaskFilter {
  std::optional<Difficulty> difficulty;
  int min_plan_nodes = 2;
  int max_plan_nodes = 1000;
  StartPlacement start = StartPlacement::kNode;
  double start_clearance = 0.30;  // metres, kRoom only
  // When set, a drawn task it refuses is drawn again (the server passes TaskCheck's test, so a
  // room node inside a wall is never a start). Unset, the draws are those of before it existed.
  std::function<bool(const NavTask&)> runnable;
};
// Seeded random tasks as the authors drew them: start and goal among room nodes outside
// invalid_rooms, the shortest plan, the start pose in the start room (see StartPlacement) facing
// the first edge with up to 20 degrees of uniform noise. kNode draws the same tasks as before
// kRoom existed. Throws std::invalid_argument when no task can satisfy the filter.
std::vector<NavTask> RandomTasks(const Area& area, int count, unsigned seed,
                                 const RandomTaskFilter& filter = {});
// How reports name a random suite: "random:N", with ",starts=room" for room starts.
std::string RandomTaskSpec(int count, StartPlacement start);

// Task lists as JSON: {"area": ..., "tasks": [{"id", "start": {"x","y","yaw"}, "start_node",
// "goal_node", "plan": [...], "source"}]}. Load throws std::invalid_argument naming the field.
std::string TasksToJson(const std::vector<NavTask>& tasks);
std::vector<NavTask> TasksFromJson(const std::string& text, const std::string& what);

}  // namespace gnbench
