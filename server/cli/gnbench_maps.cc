// gnbench-maps: look at a map bundle. info, plan, tasks, draw.
// Exit codes: 0 success, 1 a plan asked for does not exist, 2 bad input (message on stderr).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <map>

#include "server/area/area_proto.h"
#include "server/area/bundle.h"
#include "server/area/draw.h"
#include "server/area/errors.h"
#include "server/area/planner.h"
#include "server/area/tasks.h"

namespace {
using namespace gnbench;

int NodeOrFail(const Area& area, const std::string& name) {
  const int n = area.topo.FindNode(name);
  if (n < 0) throw std::runtime_error(area.name + ": unknown node '" + name + "'");
  return n;
}

void PrintInfo(const Area& area) {
  std::printf("area %s (%s)\n", area.name.c_str(), area.yaml_path.c_str());
  std::printf("size: %d x %d cells (cols x rows) at %.3f m = %.2f x %.2f m\n", area.cols, area.rows,
              area.resolution(), area.width_m(), area.height_m());
  std::map<std::string, int> kinds, categories;
  for (const Node& n : area.topo.nodes) {
    ++kinds[NodeKindName(n.kind)];
    ++categories[PlaceCategoryName(n.category)];
  }
  std::printf("nodes: %zu (", area.topo.nodes.size());
  const char* sep = "";
  for (auto& [k, v] : kinds) {
    std::printf("%s%s %d", sep, k.c_str(), v);
    sep = ", ";
  }
  std::printf("; by category: ");
  sep = "";
  for (auto& [k, v] : categories) {
    std::printf("%s%s %d", sep, k.c_str(), v);
    sep = ", ";
  }
  std::printf(")\nedges: %zu (", area.topo.edges.size());
  sep = "";
  for (Behavior b : kAllBehaviors) {
    std::printf("%s%s %d", sep, BehaviorName(b), area.topo.CountBehavior(b));
    sep = ", ";
  }
  std::map<std::string, int> room_categories;
  for (const Room& r : area.rooms) ++room_categories[PlaceCategoryName(r.category)];
  std::printf(")\nrooms: %zu (", area.rooms.size());
  sep = "";
  for (auto& [k, v] : room_categories) {
    std::printf("%s%s %d", sep, k.c_str(), v);
    sep = ", ";
  }
  std::printf(")\ninvalid rooms: %zu", area.invalid_rooms.size());
  sep = " (";
  for (const auto& r : area.invalid_rooms) {
    std::printf("%s%s", sep, r.c_str());
    sep = ", ";
  }
  std::printf("%s\n", area.invalid_rooms.empty() ? "" : ")");
  for (const auto& w : area.warnings) std::printf("warning: %s\n", w.c_str());
}

void PrintPlan(const Area& area, const Plan& plan) {
  const TopoMap& t = area.topo;
  std::printf("plan: %zu nodes, %zu edges, %.2f m\n", plan.nodes.size(), plan.edges.size(),
              plan.length_m);
  std::printf("  %s\n", t.nodes[plan.nodes[0]].name.c_str());
  for (size_t i = 0; i < plan.edges.size(); ++i) {
    std::printf("  -%s-> %s\n", BehaviorName(plan.behaviors[i]),
                t.nodes[plan.nodes[i + 1]].name.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gnbench-maps: inspect a GraphNav map bundle (area_X.yaml and the files it names)"};
  app.require_subcommand(1);
  std::string yaml, start, goal, tasks_json, out_png;
  int scale = 2;
  auto* info = app.add_subcommand("info", "nodes, edges per behaviour, rooms per category, size");
  info->add_option("AREA_YAML", yaml, "area_X.yaml")->required();
  bool json = false;
  info->add_flag("--json", json,
                 "print the whole area (rooms, nodes, edges) as JSON of proto AreaInfo");
  auto* plan = app.add_subcommand("plan", "shortest plan (fewest edges) between two nodes");
  plan->add_option("AREA_YAML", yaml)->required();
  plan->add_option("START", start, "start node name")->required();
  plan->add_option("GOAL", goal, "goal node name")->required();
  auto* tasks = app.add_subcommand("tasks", "convert an authors' task list and report each plan");
  tasks->add_option("AREA_YAML", yaml)->required();
  tasks->add_option("TASKS_JSON", tasks_json)->required();
  auto* draw = app.add_subcommand("draw", "PNG of walls, clutter, rooms, nodes and edges");
  draw->add_option("AREA_YAML", yaml)->required();
  draw->add_option("-o,--output", out_png, "output PNG")->required();
  draw->add_option("--scale", scale, "image pixels per map cell")->check(CLI::Range(1, 8));
  std::vector<std::string> draw_plan;
  draw->add_option("--plan", draw_plan, "START GOAL: highlight their plan")->expected(2);
  CLI11_PARSE(app, argc, argv);

  try {
    const Area area = LoadArea(yaml);
    if (*info) {
      if (json) {
        std::printf("%s", ToJson(ToProto(area)).c_str());
      } else {
        PrintInfo(area);
      }
    } else if (*plan) {
      const int s = NodeOrFail(area, start), g = NodeOrFail(area, goal);
      const auto p = PlanPath(area.topo, s, g);
      if (!p) {
        std::printf("no plan: %s is unreachable from %s\n", goal.c_str(), start.c_str());
        return 1;
      }
      PrintPlan(area, *p);
    } else if (*tasks) {
      const auto list = LoadAuthorTasks(tasks_json);
      int with_plan = 0, without = 0, broken = 0;
      std::printf("%5s  %-18s %-18s %-20s %-20s %6s %8s\n", "task", "start_room", "end_room",
                  "start_node", "goal_node", "edges", "length_m");
      for (const AuthorTask& t : list) {
        const ConvertedTask c = ConvertAuthorTask(area, t);
        if (!c.error.empty()) {
          ++broken;
          std::printf("%5d  %-18s %-18s error: %s\n", t.index, t.start_room.c_str(),
                      t.end_room.c_str(), c.error.c_str());
          continue;
        }
        const std::string& sn = area.topo.nodes[c.start_node].name;
        const std::string& gn = area.topo.nodes[c.goal_node].name;
        if (c.plan) {
          ++with_plan;
          std::printf("%5d  %-18s %-18s %-20s %-20s %6zu %8.2f\n", t.index, t.start_room.c_str(),
                      t.end_room.c_str(), sn.c_str(), gn.c_str(), c.plan->edges.size(),
                      c.plan->length_m);
        } else {
          ++without;
          std::printf("%5d  %-18s %-18s %-20s %-20s %6s %8s\n", t.index, t.start_room.c_str(),
                      t.end_room.c_str(), sn.c_str(), gn.c_str(), "-", "no plan");
        }
      }
      const double n = static_cast<double>(list.size());
      std::printf("tasks: %zu, with a plan: %d (%.1f%%), without a plan: %d, not convertible: %d\n",
                  list.size(), with_plan, n > 0 ? 100.0 * with_plan / n : 0.0, without, broken);
    } else if (*draw) {
      DrawOptions options;
      options.scale = scale;
      std::optional<Plan> p;
      if (!draw_plan.empty()) {
        p = PlanPath(area.topo, NodeOrFail(area, draw_plan[0]), NodeOrFail(area, draw_plan[1]));
        if (!p) {
          std::fprintf(stderr, "no plan: %s is unreachable from %s\n", draw_plan[1].c_str(),
                       draw_plan[0].c_str());
          return 1;
        }
        options.plan = &*p;
      }
      WritePngRgb(out_png, DrawArea(area, options));
      std::printf("wrote %s\n", out_png.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gnbench-maps: %s\n", e.what());
    return 2;
  }
  return 0;
}
