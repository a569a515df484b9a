// bench_episode: steps per second and real-time factor (simulated seconds per wall second; the
// paper ran at 1x, 5 Hz) of an agent on an area's authors' tasks, one worker on one core, with the
// cost per step of rendering, the agent, physics and annotation. The expert takes no depth, so it
// is measured as it runs and again with every step's depth rendered, as a learned agent needs.
//
//   bench_episode --yaml ../shared/graphnav-maps/area_5b.yaml [--agent expert] [--tasks N] [--json]
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "server/agents/builtin.h"
#include "server/area/bundle.h"
#include "server/eval/executor.h"

using namespace gnbench;

int main(int argc, char** argv) {
  CLI::App app{"bench_episode: episode throughput and its breakdown"};
  std::string yaml, agent = "expert", models = DefaultModelsDir();
  int limit = 0;
  bool json = false;
  app.add_option("--yaml", yaml, "area_X.yaml (its area_X_tasks.json beside it is the suite)")
      ->required();
  app.add_option("--agent", agent, "agent");
  app.add_option(
      "--models", models,
      "folder of the agents' weight files (default: $GNBENCH_MODELS, else models/compact)");
  app.add_option("--tasks", limit, "run only the first N tasks");
  app.add_flag("--json", json, "one JSON object per configuration");
  CLI11_PARSE(app, argc, argv);
  const AgentRegistry registry = BuiltinAgents(models);
  try {
    const Area area = LoadArea(yaml);
    const std::string tasks_json =
        (std::filesystem::path(yaml).parent_path() / (area.name + "_tasks.json")).string();
    std::vector<NavTask> tasks = AuthorsTasks(area, tasks_json);
    if (limit > 0 && static_cast<int>(tasks.size()) > limit) tasks.resize(limit);
    const auto scene = CompiledScene::Compile(area);
    if (!json) {
      std::printf("%-8s %-14s %6s %8s %10s %9s | %9s %9s %9s %9s  (ms per step)\n", "area",
                  "config", "eps", "steps", "steps/s", "realtime", "render", "agent", "physics",
                  "annotate");
    }
    for (bool render : {false, true}) {
      SuiteOptions opt;
      opt.workers = 1;
      opt.episode.keep_trace = false;
      opt.episode.always_render = render;
      const auto t0 = std::chrono::steady_clock::now();
      const auto records = RunSuite(
          {&area, scene}, tasks, [&] { return registry.Make(agent); }, opt);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      double sim = 0, tr = 0, ta = 0, tp = 0, tn = 0;
      long steps = 0;
      int episodes = 0;
      for (const EpisodeRecord& r : records) {
        if (r.steps == 0) continue;
        ++episodes;
        steps += r.steps;
        sim += r.sim_time;
        tr += r.time_render;
        ta += r.time_agent;
        tp += r.time_physics;
        tn += r.time_annotate;
      }
      const double per = steps ? 1000.0 / steps : 0;
      const std::string config = agent + (render ? "+depth" : "");
      if (json) {
        nlohmann::ordered_json j = {{"area", area.name},
                                    {"agent", agent},
                                    {"render_every_step", render},
                                    {"episodes", episodes},
                                    {"steps", steps},
                                    {"steps_per_s", steps / wall},
                                    {"realtime_factor", sim / wall},
                                    {"render_ms", tr * per},
                                    {"agent_ms", ta * per},
                                    {"physics_ms", tp * per},
                                    {"annotate_ms", tn * per}};
        std::printf("%s\n", j.dump().c_str());
      } else {
        std::printf("%-8s %-14s %6d %8ld %10.0f %8.0fx | %9.4f %9.4f %9.4f %9.4f\n",
                    area.name.c_str(), config.c_str(), episodes, steps, steps / wall, sim / wall,
                    tr * per, ta * per, tp * per, tn * per);
      }
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_episode: %s\n", e.what());
    return 2;
  }
  return 0;
}
