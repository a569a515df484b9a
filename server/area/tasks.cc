#include "server/area/tasks.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>

#include "server/area/errors.h"

namespace gnbench {

std::vector<AuthorTask> LoadAuthorTasks(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw BundleError(path, "tasks", "file not found or unreadable");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw BundleError(path, "tasks", std::string("JSON parse error: ") + e.what());
  }
  if (!j.is_object() || !j.contains("tasks") || !j["tasks"].is_array()) {
    throw BundleError(path, "tasks", "missing list \"tasks\"");
  }
  if (j.contains("pixel_order") && j["pixel_order"] != "row,col") {
    throw BundleError(path, "pixel_order", "only \"row,col\" is known");
  }
  std::vector<AuthorTask> out;
  for (size_t i = 0; i < j["tasks"].size(); ++i) {
    const auto& t = j["tasks"][i];
    const std::string item = "tasks[" + std::to_string(i) + "]";
    if (!t.is_object()) throw BundleError(path, item, "must be an object");
    AuthorTask task;
    task.index = static_cast<int>(i);
    for (const char* key : {"start_room", "end_room"}) {
      if (!t.contains(key) || !t[key].is_string())
        throw BundleError(path, item + "." + key, "must be a string");
    }
    task.start_room = t["start_room"];
    task.end_room = t["end_room"];
    for (const char* key : {"start_px", "end_px"}) {
      if (!t.contains(key) || !t[key].is_array() || t[key].size() != 2 || !t[key][0].is_number() ||
          !t[key][1].is_number()) {
        throw BundleError(path, item + "." + key, "must be [row, col]");
      }
    }
    task.start_px = {static_cast<int>(std::lround(t["start_px"][0].get<double>())),
                     static_cast<int>(std::lround(t["start_px"][1].get<double>()))};
    task.end_px = {static_cast<int>(std::lround(t["end_px"][0].get<double>())),
                   static_cast<int>(std::lround(t["end_px"][1].get<double>()))};
    if (!t.contains("start_orientation") || !t["start_orientation"].is_number() ||
        !std::isfinite(t["start_orientation"].get<double>())) {
      throw BundleError(path, item + ".start_orientation", "must be a finite number (radians)");
    }
    task.start_orientation = t["start_orientation"];
    out.push_back(std::move(task));
  }
  return out;
}

std::vector<int> EndCandidates(const Area& area, const std::string& room, const Pixel& px) {
  const TopoMap& topo = area.topo;
  const int own = topo.FindNode(room);
  if (own >= 0) return {own};
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (const Node& n : topo.nodes) {
    const double d = std::hypot(n.pixel.x() - px.col, n.pixel.y() - px.row);
    if (d < best_d) {
      best_d = d;
      best = n.index;
    }
  }
  if (best < 0) return {};
  const Node& n = topo.nodes[best];
  if (n.kind == NodeKind::kDoor) {
    const int room_node = topo.FindNode(n.room);
    if (room_node >= 0) return {room_node};
  }
  const int twin = topo.Partner(best);
  if (twin >= 0) return {best, twin};
  return {best};
}

ConvertedTask ConvertAuthorTask(const Area& area, const AuthorTask& task) {
  ConvertedTask out;
  out.source = task;
  for (const Pixel& p : {task.start_px, task.end_px}) {
    if (!area.InImage(p)) {
      out.error = "pixel (row " + std::to_string(p.row) + ", col " + std::to_string(p.col) +
                  ") lies outside the image";
      return out;
    }
  }
  const Eigen::Vector2d w = area.PixelToWorld(task.start_px.row, task.start_px.col);
  out.start_pose = {w.x(), w.y(), WrapAngle(task.start_orientation)};
  const std::vector<int> starts = EndCandidates(area, task.start_room, task.start_px);
  const std::vector<int> goals = EndCandidates(area, task.end_room, task.end_px);
  if (starts.empty() || goals.empty()) {
    out.error = "the area has no nodes";
    return out;
  }
  out.start_node = starts[0];
  out.goal_node = goals[0];
  for (int s : starts) {
    for (int g : goals) {
      std::optional<Plan> plan = PlanPath(area.topo, s, g);
      if (plan && (!out.plan || plan->edges.size() < out.plan->edges.size())) {
        out.plan = std::move(plan);
        out.start_node = s;
        out.goal_node = g;
      }
    }
  }
  return out;
}

}  // namespace gnbench
