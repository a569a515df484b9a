#include "server/eval/task.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <stdexcept>

#include "server/area/tasks.h"
#include "server/common/angles.h"

namespace gnbench {

const char* DifficultyName(Difficulty d) {
  switch (d) {
    case Difficulty::kI:
      return "I";
    case Difficulty::kII:
      return "II";
    case Difficulty::kIII:
      return "III";
  }
  return "?";
}

Difficulty DifficultyOf(int plan_nodes) {
  return plan_nodes <= 10 ? Difficulty::kI : plan_nodes <= 20 ? Difficulty::kII : Difficulty::kIII;
}

Difficulty TaskDifficulty(const NavTask& t) {
  return DifficultyOf(static_cast<int>(t.plan.size()));
}

ResolvedTask ResolveTask(const Area& area, const NavTask& task) {
  ResolvedTask r;
  r.task = &task;
  const TopoMap& topo = area.topo;
  if (!task.error.empty()) {
    r.error = "task " + std::to_string(task.id) + ": " + task.error;
    return r;
  }
  if (task.area != area.name) {
    r.error = "task " + std::to_string(task.id) + ": area '" + task.area + "' is not " + area.name;
    return r;
  }
  if (!std::isfinite(task.start.x) || !std::isfinite(task.start.y) ||
      !std::isfinite(task.start.yaw)) {
    r.error = "task " + std::to_string(task.id) + ": start pose must be finite";
    return r;
  }
  r.start_node = topo.FindNode(task.start_node);
  r.goal_node = topo.FindNode(task.goal_node);
  if (r.start_node < 0 || r.goal_node < 0) {
    r.error = "task " + std::to_string(task.id) + ": unknown node '" +
              (r.start_node < 0 ? task.start_node : task.goal_node) + "'";
    return r;
  }
  if (task.plan.empty()) {
    r.error = "task " + std::to_string(task.id) + ": no plan from " + task.start_node + " to " +
              task.goal_node;
    return r;
  }
  if (task.plan.front() != task.start_node || task.plan.back() != task.goal_node) {
    r.error = "task " + std::to_string(task.id) + ": plan must run from start_node to goal_node";
    return r;
  }
  for (size_t i = 0; i < task.plan.size(); ++i) {
    const int n = topo.FindNode(task.plan[i]);
    if (n < 0) {
      r.error =
          "task " + std::to_string(task.id) + ": plan names unknown node '" + task.plan[i] + "'";
      return r;
    }
    r.plan.nodes.push_back(n);
    if (i == 0) continue;
    const int e = topo.FindEdge(r.plan.nodes[i - 1], n);
    if (e < 0) {
      r.error = "task " + std::to_string(task.id) + ": plan has no edge " + task.plan[i - 1] +
                " -> " + task.plan[i];
      return r;
    }
    r.plan.edges.push_back(e);
    r.plan.behaviors.push_back(topo.edges[e].behavior);
    r.plan.length_m += topo.edges[e].length;
  }
  return r;
}

namespace {
NavTask FromPlan(const Area& area, int id, const Pose2& start, int s, int g,
                 const std::optional<Plan>& plan, const std::string& source) {
  NavTask t;
  t.id = id;
  t.area = area.name;
  t.start = start;
  t.start_node = area.topo.nodes[s].name;
  t.goal_node = area.topo.nodes[g].name;
  if (plan) {
    for (int n : plan->nodes) t.plan.push_back(area.topo.nodes[n].name);
  }
  t.source = source;
  return t;
}
}  // namespace

std::vector<NavTask> AuthorsTasks(const Area& area, const std::string& tasks_json) {
  std::vector<NavTask> out;
  const std::string file = std::filesystem::path(tasks_json).filename().string();
  for (const AuthorTask& a : LoadAuthorTasks(tasks_json)) {
    const ConvertedTask c = ConvertAuthorTask(area, a);
    const std::string source = "authors:" + file + "#" + std::to_string(a.index);
    if (!c.error.empty()) {
      NavTask bad;
      bad.id = static_cast<int>(out.size());
      bad.area = area.name;
      bad.start_node = a.start_room;
      bad.goal_node = a.end_room;
      bad.source = source;
      bad.error = file + ": tasks[" + std::to_string(a.index) + "]: " + c.error;
      out.push_back(std::move(bad));
      continue;
    }
    out.push_back(FromPlan(area, static_cast<int>(out.size()), c.start_pose, c.start_node,
                           c.goal_node, c.plan, source));
  }
  return out;
}

const char* StartPlacementName(StartPlacement p) {
  return p == StartPlacement::kRoom ? "room" : "node";
}

StartPlacement StartPlacementFromName(const std::string& name, const std::string& field) {
  if (name == "node") return StartPlacement::kNode;
  if (name == "room") return StartPlacement::kRoom;
  throw std::invalid_argument(field + ": 'node' or 'room', got '" + name + "'");
}

std::string RandomTaskSpec(int count, StartPlacement start) {
  return "random:" + std::to_string(count) + (start == StartPlacement::kRoom ? ",starts=room" : "");
}

std::vector<NavTask> RandomTasks(const Area& area, int count, unsigned seed,
                                 const RandomTaskFilter& filter) {
  if (count < 1) throw std::invalid_argument("random tasks: count must be at least 1");
  const TopoMap& topo = area.topo;
  std::vector<int> rooms;
  for (const Room& r : area.rooms) {
    if (r.node >= 0 && !r.invalid && r.category == PlaceCategory::kRoom) rooms.push_back(r.node);
  }
  if (rooms.size() < 2)
    throw std::invalid_argument(area.name + ": fewer than two valid room nodes for random tasks");
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, rooms.size() - 1);
  std::uniform_real_distribution<double> noise(-20.0, 20.0);
  // kRoom: the cells of each start room (by its room node) clear enough for a start, found once.
  std::map<int, std::vector<Pixel>> cells_of;
  auto room_cells = [&](int node) -> const std::vector<Pixel>& {
    auto [it, fresh] = cells_of.try_emplace(node);
    if (!fresh) return it->second;
    for (const Room& r : area.rooms) {
      if (r.node != node) continue;
      for (int row = r.bbox_min.row; row <= r.bbox_max.row; ++row) {
        for (int col = r.bbox_min.col; col <= r.bbox_max.col; ++col) {
          if (area.semantic.at(row, col) == r.id &&
              area.clearance.at(row, col) >= filter.start_clearance) {
            it->second.push_back({row, col});
          }
        }
      }
    }
    return it->second;
  };
  std::vector<NavTask> out;
  const int max_tries = 200 * count + 1000;
  for (int tries = 0; static_cast<int>(out.size()) < count; ++tries) {
    if (tries > max_tries)
      throw std::invalid_argument(area.name + ": no random task satisfies the filter");
    const int s = rooms[pick(rng)], g = rooms[pick(rng)];
    const double yaw_noise = noise(rng);
    if (s == g) continue;
    const auto plan = PlanPath(topo, s, g);
    if (!plan) continue;
    const int n = static_cast<int>(plan->nodes.size());
    if (n < filter.min_plan_nodes || n > filter.max_plan_nodes) continue;
    if (filter.difficulty && DifficultyOf(n) != *filter.difficulty) continue;
    Eigen::Vector2d start = topo.nodes[s].world;
    if (filter.start == StartPlacement::kRoom) {
      const std::vector<Pixel>& cells = room_cells(s);
      if (cells.empty()) continue;  // no cell of the room is clear enough: another draw
      const Pixel c = cells[std::uniform_int_distribution<size_t>(0, cells.size() - 1)(rng)];
      start = area.PixelToWorld(c.row, c.col);
    }
    const double yaw = WrapAngle(topo.edges[plan->edges[0]].heading + Radians(yaw_noise));
    NavTask task =
        FromPlan(area, static_cast<int>(out.size()), {start.x(), start.y(), yaw}, s, g, plan,
                 "random:seed=" + std::to_string(seed) + "#" + std::to_string(out.size()));
    if (filter.runnable && !filter.runnable(task)) continue;
    out.push_back(std::move(task));
  }
  return out;
}

std::string TasksToJson(const std::vector<NavTask>& tasks) {
  nlohmann::ordered_json j;
  j["area"] = tasks.empty() ? "" : tasks[0].area;
  j["tasks"] = nlohmann::json::array();
  for (const NavTask& t : tasks) {
    nlohmann::ordered_json o;
    o["id"] = t.id;
    o["area"] = t.area;
    o["start"] = {{"x", t.start.x}, {"y", t.start.y}, {"yaw", t.start.yaw}};
    o["start_node"] = t.start_node;
    o["goal_node"] = t.goal_node;
    o["plan"] = t.plan;
    o["source"] = t.source;
    if (!t.error.empty()) o["error"] = t.error;
    j["tasks"].push_back(o);
  }
  return j.dump(1) + "\n";
}

std::vector<NavTask> TasksFromJson(const std::string& text, const std::string& what) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(what + ": JSON parse error: " + e.what());
  }
  if (!j.is_object() || !j.contains("tasks") || !j["tasks"].is_array()) {
    throw std::invalid_argument(what + ": missing list \"tasks\"");
  }
  std::vector<NavTask> out;
  for (size_t i = 0; i < j["tasks"].size(); ++i) {
    const auto& o = j["tasks"][i];
    const std::string item = what + ": tasks[" + std::to_string(i) + "]";
    auto str = [&](const char* key) {
      if (!o.contains(key) || !o[key].is_string())
        throw std::invalid_argument(item + "." + key + ": must be a string");
      return o[key].get<std::string>();
    };
    NavTask t;
    t.id = static_cast<int>(i);
    t.area = o.contains("area") ? str("area") : j.value("area", "");
    if (!o.contains("start") || !o["start"].is_object())
      throw std::invalid_argument(item + ".start: must be {x, y, yaw}");
    for (const char* k : {"x", "y", "yaw"}) {
      if (!o["start"].contains(k) || !o["start"][k].is_number()) {
        throw std::invalid_argument(item + ".start." + k + ": must be a number");
      }
    }
    t.start = {o["start"]["x"], o["start"]["y"], o["start"]["yaw"]};
    t.start_node = str("start_node");
    t.goal_node = str("goal_node");
    if (!o.contains("plan") || !o["plan"].is_array())
      throw std::invalid_argument(item + ".plan: must be a list of node names");
    for (const auto& n : o["plan"]) {
      if (!n.is_string()) throw std::invalid_argument(item + ".plan: must be a list of node names");
      t.plan.push_back(n);
    }
    t.source = o.contains("source") ? str("source") : "file";
    if (o.contains("error")) t.error = str("error");
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace gnbench
