// gnbench-maps: look at a map bundle. info, plan, tasks, draw; topo builds a topological map from
// the png and .mat, compare-topo scores one against another.
// Exit codes: 0 success, 1 a plan asked for does not exist, 2 bad input (message on stderr).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include "server/area/area_proto.h"
#include "server/area/bundle.h"
#include "server/area/draw.h"
#include "server/area/errors.h"
#include "server/area/planner.h"
#include "server/area/tasks.h"
#include "server/area/topo_builder.h"
#include "server/area/topo_compare.h"
#include "server/cli/maps_check.h"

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

int BuildTopo(const std::string& yaml, const std::string& graph_out, const std::string& yaml_out,
              const std::vector<std::string>& params, const std::string& repair,
              const RepairSettings& settings) {
  TopoBuildOptions options;
  for (const std::string& p : params) {
    const size_t eq = p.find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument("--param " + p + ": give NAME=VALUE (docs/topo.md)");
    SetTopoOption(options, p.substr(0, eq), p.substr(eq + 1));
  }
  const Area area = LoadArea(yaml, GraphLoad::kSkip);
  const TopoBuildResult built = BuildTopoMap(area, options);
  const nlohmann::json graph =
      repair == "none" ? built.graph
                       : RepairBuiltGraph(area, built.graph, WithMode(settings, repair));
  {
    std::ofstream f(graph_out);
    f << graph.dump() << "\n";
    f.close();
    if (!f) throw BundleError(graph_out, "graph", "cannot write the file");
  }
  // Read back through the importer: the file must load as any authors' graph does.
  Area check = area;
  ReadGraphFile(check, graph_out);
  const TopoBuildStats& s = built.stats;
  std::printf("wrote %s: %zu nodes, %zu edges (", graph_out.c_str(), check.topo.nodes.size(),
              check.topo.edges.size());
  const char* sep = "";
  for (Behavior b : kAllBehaviors) {
    std::printf("%s%s %d", sep, BehaviorName(b), check.topo.CountBehavior(b));
    sep = ", ";
  }
  std::printf(
      ")\nrooms with a node: %d, doors: %d, stations: %d, junctions: %d, corners: %d, "
      "dead ends: %d\n",
      s.rooms_with_node, s.doors, s.stations, s.junctions, s.corners, s.dead_ends);
  if (!s.rooms_without_door.empty()) {
    std::printf("rooms without a door to a corridor (no node):");
    for (const auto& r : s.rooms_without_door) std::printf(" %s", r.c_str());
    std::printf("\n");
  }
  if (!yaml_out.empty()) {
    WriteAreaYaml(area, yaml_out, graph_out);
    LoadArea(yaml_out);
    std::printf("wrote %s\n", yaml_out.c_str());
  }
  return 0;
}

int CompareTopo(const std::string& yaml, const std::string& auto_json,
                const std::string& authors_json, std::string tasks_json, double radius,
                bool as_json) {
  const Area base = LoadArea(yaml, GraphLoad::kSkip);
  Area built = base, reference = base;
  ReadGraphFile(built, auto_json);
  // The authors' node_sizes belong to their own graph.
  const bool own =
      !base.meta.graph_file.empty() &&
      std::filesystem::exists(std::filesystem::path(yaml).parent_path() / base.meta.graph_file) &&
      std::filesystem::equivalent(std::filesystem::path(yaml).parent_path() / base.meta.graph_file,
                                  authors_json);
  ReadGraphFile(reference, authors_json, own ? NodeSizes::kFromYaml : NodeSizes::kNone);
  if (tasks_json.empty()) {
    tasks_json = (std::filesystem::path(yaml).parent_path() / (base.name + "_tasks.json")).string();
  }
  const TopoComparison c = CompareTopoMaps(built, reference, LoadAuthorTasks(tasks_json), radius);
  if (as_json) {
    std::printf("%s\n", ToJson(c).dump(2).c_str());
    return 0;
  }
  std::printf("area %s: %s against %s, nodes matched by kind within %.2f m\n", base.name.c_str(),
              auto_json.c_str(), authors_json.c_str(), c.radius_m);
  std::printf("%-9s %6s %8s %8s %12s\n", "nodes", "built", "authors", "matched", "mean dist m");
  for (const NodeKindScore& s : c.nodes) {
    std::printf("%-9s %6d %8d %8d %12.2f\n", s.kind.c_str(), s.built, s.reference, s.matched,
                s.mean_distance_m);
  }
  std::printf(
      "edges: built %d, authors %d; of the authors' edges between matched nodes (%d), "
      "built too: %d, same behaviour: %d\n",
      c.built_edges, c.reference_edges, c.comparable_edges, c.edges_found, c.behaviors_equal);
  std::printf(
      "plans: %d of %d tasks have the authors' behaviour sequence (%.1f%%); without a "
      "plan on the built map: %d\n",
      c.plans_agree, c.tasks, 100.0 * c.plan_agreement, c.tasks_without_built_plan);
  for (const PlanDifference& d : c.differences) {
    std::printf("  task %d %s -> %s: authors '%s', built '%s'\n", d.task, d.start_room.c_str(),
                d.end_room.c_str(), d.reference.c_str(), d.built.c_str());
  }
  return 0;
}

struct MapsFlags {
  std::string yaml, start, goal, tasks_json, out_png;
  int scale = 2;
  bool json = false;
  std::vector<std::string> draw_plan;
  std::string graph_out, yaml_out, auto_json, authors_json;
  std::vector<std::string> topo_params;
  std::string repair = "robust";
  RepairSettings repair_settings;
  double radius = 1.0;
  bool compare_json = false;
  CheckFlags check_flags;
  RepairFlags repair_flags;
  CLI::App *info, *plan, *tasks, *draw, *topo, *compare, *check, *repair_cmd;  // the subcommands
};

// --threads of the check's searches (the same output for any number).
void AddThreads(CLI::App& cmd, int& threads) {
  cmd.add_option("--threads", threads,
                 "threads of the check's searches, 0 for one per core (the output is the same)")
      ->check(CLI::Range(0, 256));
}

void AddFlags(CLI::App& app, MapsFlags& f) {
  app.require_subcommand(1);
  f.info = app.add_subcommand("info", "nodes, edges per behaviour, rooms per category, size");
  f.info->add_option("AREA_YAML", f.yaml, "area_X.yaml")->required();
  f.info->add_flag("--json", f.json,
                   "print the whole area (rooms, nodes, edges) as JSON of proto AreaInfo");
  f.plan = app.add_subcommand("plan", "shortest plan (fewest edges) between two nodes");
  f.plan->add_option("AREA_YAML", f.yaml)->required();
  f.plan->add_option("START", f.start, "start node name")->required();
  f.plan->add_option("GOAL", f.goal, "goal node name")->required();
  f.tasks = app.add_subcommand("tasks", "convert an authors' task list and report each plan");
  f.tasks->add_option("AREA_YAML", f.yaml)->required();
  f.tasks->add_option("TASKS_JSON", f.tasks_json)->required();
  f.draw = app.add_subcommand("draw", "PNG of walls, clutter, rooms, nodes and edges");
  f.draw->add_option("AREA_YAML", f.yaml)->required();
  f.draw->add_option("-o,--output", f.out_png, "output PNG")->required();
  f.draw->add_option("--scale", f.scale, "image pixels per map cell")->check(CLI::Range(1, 8));
  f.draw->add_option("--plan", f.draw_plan, "START GOAL: highlight their plan")->expected(2);
  f.topo = app.add_subcommand(
      "topo", "build a topological map (authors' json) from the area's png and .mat alone");
  f.topo->add_option("AREA_YAML", f.yaml)->required();
  f.topo->add_option("-o,--output", f.graph_out, "output graph json")->required();
  f.topo->add_option("--yaml", f.yaml_out,
                     "also write a bundle yaml for the area's png and .mat with this graph");
  f.topo
      ->add_option("--param", f.topo_params,
                   "NAME=VALUE: a builder option other than its default (docs/topo.md), repeatable")
      ->allow_extra_args(false);
  f.topo
      ->add_option("--repair", f.repair,
                   "robust (a path with the expert's margins), strict or passing (robust, and "
                   "no edit makes a new problem, or an edge or room pair fail that passed), "
                   "plain (any plan-consistent path) or none (the map as built)")
      ->check(CLI::IsMember({"robust", "strict", "passing", "plain", "none"}));
  f.topo->add_flag("--transit", f.repair_settings.allow_transit,
                   "let plans pass through rooms other than their start and goal");
  AddThreads(*f.topo, f.repair_settings.threads);
  f.check = app.add_subcommand(
      "check", "whether the robot can follow the map: edges, room pairs, plans through rooms");
  f.check->add_option("AREA_YAML", f.check_flags.yaml)->required();
  f.check->add_option("--pictures", f.check_flags.pictures, "write a PNG per problem here");
  f.check->add_option("--starts", f.check_flags.starts_per_room, "starts tried per room")
      ->check(CLI::Range(1, 64));
  f.check->add_flag("--json", f.check_flags.json, "print one JSON object");
  AddThreads(*f.check, f.check_flags.threads);
  f.repair_cmd = app.add_subcommand(
      "repair",
      "check the bundle's own map and repair it as gnbench-maps topo repairs a built one");
  f.repair_cmd->add_option("AREA_YAML", f.repair_flags.yaml)->required();
  f.repair_cmd->add_option("-o,--output", f.repair_flags.graph_out, "output graph json")
      ->required();
  f.repair_cmd->add_option("--yaml", f.repair_flags.yaml_out,
                           "also write a bundle yaml for the area's png and .mat with this graph");
  f.repair_cmd
      ->add_option("--repair", f.repair_flags.mode,
                   "robust, strict, passing or plain (docs/mapcheck.md)")
      ->check(CLI::IsMember({"robust", "strict", "passing", "plain"}));
  f.repair_cmd->add_flag("--transit", f.repair_flags.transit,
                         "let plans pass through rooms other than their start and goal");
  AddThreads(*f.repair_cmd, f.repair_flags.threads);
  f.compare = app.add_subcommand(
      "compare-topo", "score a built topological map against the authors' (nodes, edges, plans)");
  f.compare->add_option("AREA_YAML", f.yaml)->required();
  f.compare->add_option("AUTO_JSON", f.auto_json, "the built graph json")->required();
  f.compare->add_option("AUTHORS_JSON", f.authors_json, "the hand-made graph json")->required();
  f.compare->add_option("--tasks", f.tasks_json,
                        "tasks json (default: AREA_tasks.json beside the yaml)");
  f.compare->add_option("--radius", f.radius, "metres within which nodes of a kind match")
      ->check(CLI::PositiveNumber);
  f.compare->add_flag("--json", f.compare_json,
                      "print one JSON object (plan_agreement: a fraction)");
}

int RunPlan(const Area& area, const MapsFlags& f) {
  const int s = NodeOrFail(area, f.start), g = NodeOrFail(area, f.goal);
  const auto p = PlanPath(area.topo, s, g);
  if (!p) {
    std::printf("no plan: %s is unreachable from %s\n", f.goal.c_str(), f.start.c_str());
    return 1;
  }
  PrintPlan(area, *p);
  return 0;
}

int RunTasks(const Area& area, const std::string& tasks_json) {
  const auto list = LoadAuthorTasks(tasks_json);
  int with_plan = 0, without = 0, broken = 0;
  std::printf("%5s  %-18s %-18s %-20s %-20s %6s %8s\n", "task", "start_room", "end_room",
              "start_node", "goal_node", "edges", "length_m");
  for (const AuthorTask& t : list) {
    const ConvertedTask c = ConvertAuthorTask(area, t);
    if (!c.error.empty()) {
      ++broken;
      std::printf("%5d  %-18s %-18s error: %s\n", t.index, t.start_room.c_str(), t.end_room.c_str(),
                  c.error.c_str());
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
  return 0;
}

int RunDraw(const Area& area, const MapsFlags& f) {
  DrawOptions options;
  options.scale = f.scale;
  std::optional<Plan> p;
  if (!f.draw_plan.empty()) {
    p = PlanPath(area.topo, NodeOrFail(area, f.draw_plan[0]), NodeOrFail(area, f.draw_plan[1]));
    if (!p) {
      std::fprintf(stderr, "no plan: %s is unreachable from %s\n", f.draw_plan[1].c_str(),
                   f.draw_plan[0].c_str());
      return 1;
    }
    options.plan = &*p;
  }
  WritePngRgb(f.out_png, DrawArea(area, options));
  std::printf("wrote %s\n", f.out_png.c_str());
  return 0;
}

int Run(const MapsFlags& f) {
  if (*f.topo)
    return BuildTopo(f.yaml, f.graph_out, f.yaml_out, f.topo_params, f.repair, f.repair_settings);
  if (*f.check) return RunMapCheck(f.check_flags);
  if (*f.repair_cmd) return RunMapRepair(f.repair_flags);
  if (*f.compare)
    return CompareTopo(f.yaml, f.auto_json, f.authors_json, f.tasks_json, f.radius, f.compare_json);
  const Area area = LoadArea(f.yaml);
  if (*f.info) {
    if (f.json) {
      std::printf("%s", ToJson(ToProto(area)).c_str());
    } else {
      PrintInfo(area);
    }
    return 0;
  }
  if (*f.plan) return RunPlan(area, f);
  if (*f.tasks) return RunTasks(area, f.tasks_json);
  if (*f.draw) return RunDraw(area, f);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gnbench-maps: inspect a GraphNav map bundle (area_X.yaml and the files it names)"};
  MapsFlags f;
  AddFlags(app, f);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; a bad flag is bad input: 2, as the subcommands' (check's 1 means
    // problems found).
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    return Run(f);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gnbench-maps: %s\n", e.what());
    return 2;
  }
}
