// gnbench-fig6: the paper's Fig. 6 for one episode of graphnav or graphnav_pf: the map around
// the robot at evenly spaced steps with the GLN's edge probabilities as arrow shading (see
// server/nav/localization_plot.h), and the episode's outcome on stdout.
//
//   gnbench-fig6 --yaml ../shared/graphnav-maps/area_3.yaml --task 5 --out results/fig6.png
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>

#include "server/agents/builtin.h"
#include "server/area/bundle.h"
#include "server/area/image_io.h"
#include "server/eval/executor.h"
#include "server/nav/graphnav_agent.h"
#include "server/nav/localization_plot.h"
#include "server/nav/model_set.h"

using namespace gnbench;

int main(int argc, char** argv) {
  CLI::App app{"gnbench-fig6: the GLN's edge probabilities over one episode"};
  std::string yaml, tasks_json, out, agent = "graphnav_pf", models = DefaultModelsDir();
  int task_id = 0, panels = 4;
  unsigned seed = 0;
  app.add_option("--yaml", yaml, "AREA.yaml")->required();
  app.add_option("--tasks", tasks_json, "task list (default: AREA_tasks.json beside the yaml)");
  app.add_option("--task", task_id, "task id");
  app.add_option("--agent", agent, "graphnav or graphnav_pf")
      ->check(CLI::IsMember({"graphnav", "graphnav_pf"}));
  app.add_option("--panels", panels, "panels")->check(CLI::Range(1, 12));
  app.add_option("--seed", seed, "suite seed (the episode is seeded as gnbench-eval seeds it)");
  app.add_option("--models", models, "models folder");
  std::string protocol = "authors";
  app.add_option("--protocol", protocol, "the episode's protocol (as gnbench-eval's)")
      ->check(CLI::IsMember({"authors", "neighbour", "gnbench", "gnbench_neighbour"}));
  app.add_option("--out", out, "PNG")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    const Area area = LoadArea(yaml);
    if (tasks_json.empty())
      tasks_json =
          (std::filesystem::path(yaml).parent_path() / (area.name + "_tasks.json")).string();
    const std::vector<NavTask> tasks = AuthorsTasks(area, tasks_json);
    const auto it =
        std::find_if(tasks.begin(), tasks.end(), [&](const NavTask& t) { return t.id == task_id; });
    if (it == tasks.end())
      throw std::invalid_argument("--task: no task " + std::to_string(task_id) + " in " +
                                  tasks_json);
    const ModelSet set(models);
    GraphNavAgent nav(*set.behaviors(), set.localizer(),
                      agent == "graphnav_pf" ? kGraphNavParticles : 0);
    nav.set_record(true);
    EpisodeOptions ro;
    ro.keep_trace = true;
    ro.protocol = ProtocolFromName(protocol);
    EpisodeExecutor executor;
    const EpisodeRecord rec = executor.Run({&area, CompiledScene::Compile(area)}, *it, nav,
                                           EpisodeSeed(seed, it->id), ro);
    WritePngRgb(out, PaintLocalization(area, rec, nav.trace(), panels));
    std::printf("%s task %d: %s%s%s, %d steps, plan completion %.2f -> %s\n", area.name.c_str(),
                it->id, OutcomeName(rec.outcome), rec.reason.empty() ? "" : ": ",
                rec.reason.c_str(), rec.steps, rec.plan_completion, out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gnbench-fig6: %s\n", e.what());
    return 2;
  }
  return 0;
}
