#include "server/cli/maps_check.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "server/area/bundle.h"
#include "server/area/errors.h"
#include "server/area/topo_builder.h"
#include "server/mapcheck/map_check.h"
#include "server/mapcheck/map_problem.h"
#include "server/mapcheck/map_repair.h"

namespace gnbench {

int CheckThreads(int threads) {
  return threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

int RunMapCheck(const CheckFlags& f) {
  const Area area = LoadArea(f.yaml);
  MapCheckOptions options;
  options.starts_per_room = f.starts_per_room;
  options.threads = CheckThreads(f.threads);
  const MapCheckReport report = CheckMap(area, options);
  if (!f.pictures.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(f.pictures, ec);
    if (ec)
      throw BundleError(f.pictures, "--pictures", "cannot create the folder: " + ec.message());
    for (size_t i = 0; i < report.problems.size(); ++i) {
      char name[64];
      std::snprintf(name, sizeof name, "problem_%03zu_%s.png", i,
                    ProblemKindName(report.problems[i].kind));
      WritePngRgb((std::filesystem::path(f.pictures) / name).string(),
                  DrawProblem(area, report.problems[i]));
    }
  }
  if (f.json) {
    std::printf("%s\n", CheckReportJson(area, report).dump(2).c_str());
    return report.ok() ? 0 : 1;
  }
  std::printf("%s: %d edges, %d room pairs from %d starts checked\n", f.yaml.c_str(),
              report.edges_checked, report.pairs_checked, report.starts);
  for (size_t i = 0; i < report.problems.size(); ++i) {
    std::printf("  %3zu %s\n", i, DescribeProblem(area, report.problems[i]).c_str());
  }
  std::printf("problems: %zu (edges %d, routes %d, no plan %d, transit %d)%s\n",
              report.problems.size(), report.Count(ProblemKind::kEdge),
              report.Count(ProblemKind::kRoute), report.Count(ProblemKind::kNoPlan),
              report.Count(ProblemKind::kTransit), report.ok() ? ": the map passes" : "");
  return report.ok() ? 0 : 1;
}

RepairSettings WithMode(RepairSettings settings, const std::string& mode) {
  settings.robust = mode != "plain";
  settings.keep = mode == "strict"    ? KeepRule::kNoNewProblem
                  : mode == "passing" ? KeepRule::kNoNewFailure
                                      : KeepRule::kFewer;
  return settings;
}

int RunMapRepair(const RepairFlags& f) {
  const Area area = LoadArea(f.yaml);
  RepairSettings settings;
  settings.allow_transit = f.transit;
  settings.threads = f.threads;
  settings = WithMode(settings, f.mode);
  bool passes = false;
  const nlohmann::json graph = RepairBuiltGraph(area, GraphJsonOf(area.topo), settings, &passes);
  {
    std::ofstream out(f.graph_out);
    out << graph.dump() << "\n";
    out.close();
    if (!out) throw BundleError(f.graph_out, "graph", "cannot write the file");
  }
  Area repaired = area;
  ReadGraphFile(repaired, f.graph_out);
  std::printf("wrote %s: %zu nodes, %zu edges\n", f.graph_out.c_str(), repaired.topo.nodes.size(),
              repaired.topo.edges.size());
  if (!f.yaml_out.empty()) {
    WriteAreaYaml(area, f.yaml_out, f.graph_out);
    LoadArea(f.yaml_out);
    std::printf("wrote %s\n", f.yaml_out.c_str());
  }
  return passes ? 0 : 1;
}

nlohmann::json RepairBuiltGraph(const Area& base, const nlohmann::json& graph,
                                const RepairSettings& settings, bool* passes) {
  Area area = base;
  SetGraph(area, graph, "the built graph");
  MapRepairOptions options;
  options.allow_transit = settings.allow_transit;
  options.keep = settings.keep;
  options.check.robust = settings.robust;
  options.check.threads = CheckThreads(settings.threads);
  const MapRepairResult r = RepairMap(area, options);
  auto counts = [](const MapCheckReport& c) {
    char line[160];
    std::snprintf(line, sizeof line, "%zu problems (edges %d, routes %d, no plan %d, transit %d)",
                  c.problems.size(), c.Count(ProblemKind::kEdge), c.Count(ProblemKind::kRoute),
                  c.Count(ProblemKind::kNoPlan), c.Count(ProblemKind::kTransit));
    return std::string(line);
  };
  std::printf("check of the built map: %s\n", counts(r.before).c_str());
  for (const std::string& e : r.edits) std::printf("  repair: %s\n", e.c_str());
  std::printf("check after %zu repairs: %s\n", r.edits.size(), counts(r.after).c_str());
  Area repaired = base;
  SetGraph(repaired, r.graph, "the repaired graph");
  for (const MapProblem& p : r.after.problems) {
    std::printf("  left: %s\n", DescribeProblem(repaired, p).c_str());
  }
  if (passes) *passes = r.after.ok();
  return r.graph;
}

}  // namespace gnbench
