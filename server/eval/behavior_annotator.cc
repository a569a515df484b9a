#include "server/eval/behavior_annotator.h"

#include <cmath>

#include "server/area/tasks.h"

namespace gnbench {

std::vector<int> AnnotateBehaviors(const Area& area, const std::vector<Pose2>& poses,
                                   const BehaviorAnnotationOptions& o) {
  const int n = static_cast<int>(poses.size());
  std::vector<int> labels(n, -1);
  if (n == 0) return labels;
  // Room per frame; frames outside every room keep the last room seen.
  std::vector<const Room*> room(n, nullptr);
  for (int i = 0; i < n; ++i) {
    room[i] = area.RoomAt({poses[i].x, poses[i].y});
    if (!room[i] && i > 0) room[i] = room[i - 1];
  }
  for (int i = 0; i < n && !room[i]; ++i) labels[i] = -1;
  auto dist = [&](int a, int b) {
    return std::hypot(poses[a].x - poses[b].x, poses[a].y - poses[b].y);
  };
  // Rooms in the paper's sense for "entered a room" and "left a room": offices, conference rooms,
  // copy rooms, storage rooms, pantries and bathrooms.
  auto is_room = [](const Room* r) {
    return r && r->category == PlaceCategory::kRoom && r->prefix != "auditorium";
  };
  // 1. Transition points: turns, else straight into a room, else corridor follow.
  for (int t = 1; t < n; ++t) {
    if (!room[t] || !room[t - 1] || room[t] == room[t - 1]) continue;
    double forward = 0, backward = 0;
    for (int k = t; k < n && dist(k, t) < o.radius; ++k) {
      const double d = WrapAngle(poses[k].yaw - poses[t].yaw);
      if (std::abs(d) > std::abs(forward)) forward = d;
    }
    for (int k = t; k >= 0 && dist(k, t) < o.radius; --k) {
      const double d = WrapAngle(poses[t].yaw - poses[k].yaw);
      if (std::abs(d) > std::abs(backward)) backward = d;
    }
    const double delta = std::abs(forward) >= std::abs(backward) ? forward : backward;
    int label;
    if (std::abs(delta) > o.turn_angle) {
      label = static_cast<int>(delta > 0 ? Behavior::kTurnLeft : Behavior::kTurnRight);
    } else {
      label = static_cast<int>(is_room(room[t]) ? Behavior::kStraight : Behavior::kCorridorFollow);
    }
    const Room* a = room[t - 1];
    const Room* b = room[t];
    for (int k = 0; k < n; ++k) {
      if (dist(k, t) >= o.radius) continue;
      if (room[k] != a && room[k] != b) continue;  // a third room is not part of this transition
      labels[k] = label;
    }
  }
  // 2. Find door: from the start until the first transition from a room to a hallway.
  for (int t = 1; t < n; ++t) {
    if (is_room(room[t - 1]) && room[t] && room[t]->category == PlaceCategory::kHallway) {
      for (int k = 0; k < t; ++k) {
        if (labels[k] < 0) labels[k] = static_cast<int>(Behavior::kFindDoor);
      }
      break;
    }
  }
  // 3. Corridor follow: what is left in hallways, open spaces and lounges.
  for (int k = 0; k < n; ++k) {
    if (labels[k] < 0 && room[k] && room[k]->category != PlaceCategory::kRoom) {
      labels[k] = static_cast<int>(Behavior::kCorridorFollow);
    }
  }
  return labels;
}

}  // namespace gnbench
