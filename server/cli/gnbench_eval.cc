// gnbench-eval: run a task suite with an agent and write the paper's reports, without the server.
//
//   gnbench-eval --maps DIR --area area_3 --agent expert --tasks authors --seed 1 --workers 2 --out
//   DIR
//   --tasks authors | random:N | FILE (an authors' area_X_tasks.json, or a gnbench task list)
// Exit codes: 0 success, 2 bad input (message on stderr).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "server/agents/builtin.h"
#include "server/area/bundle.h"
#include "server/eval/executor.h"
#include "server/eval/plots.h"
#include "server/eval/report.h"
#include "server/eval/task_check.h"

namespace fs = std::filesystem;
using namespace gnbench;

namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("--tasks: cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void Write(const fs::path& p, const std::string& s) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << s;
    if (!out) throw std::runtime_error("cannot write " + p.string());
  }
  fs::rename(tmp, p);  // never a half-written report
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gnbench-eval: run a navigation task suite and report the paper's metrics"};
  std::vector<std::string> maps_dirs;
  std::string area_name = "demo", agent = "expert", tasks_spec = "authors", out_dir, difficulty;
  unsigned seed = 0;
  int workers = 1, max_steps = 0;
  bool no_pictures = false, traces = false;
  std::string protocol = "authors", models = DefaultModelsDir();
  app.add_option("--maps", maps_dirs,
                 "folder of area_X.yaml bundles (repeatable; the demo area is always there)");
  app.add_option("--area", area_name, "area name (the yaml's stem), e.g. area_3 or demo");
  app.add_option("--agent", agent,
                 "agent: expert, gtl, graphnav, graphnav_pf, phasenet or behavrnn");
  app.add_option(
      "--models", models,
      "folder of the agents' weight files (default: $GNBENCH_MODELS, else models/compact)");
  app.add_option("--tasks", tasks_spec, "authors | random:N | FILE");
  app.add_option("--difficulty", difficulty, "with random:N, only I, II or III")
      ->check(CLI::IsMember({"I", "II", "III"}));
  app.add_option("--seed", seed, "seed of random tasks and of the episodes");
  app.add_option("--workers", workers, "worker threads")->check(CLI::Range(1, 256));
  app.add_option("--max-steps", max_steps, "step limit per episode (default: by plan length)")
      ->check(CLI::PositiveNumber);
  app.add_option("--out", out_dir, "output folder for report.json, report.md, episodes.csv")
      ->required();
  app.add_option("--protocol", protocol,
                 "authors (the authors' evaluation code, the default), neighbour (authors plus the "
                 "dataset annotator's neighbour rule), gnbench (exact rooms, the start unjudged, "
                 "gnbench's stuck rule) or gnbench_neighbour")
      ->check(CLI::IsMember({"authors", "neighbour", "gnbench", "gnbench_neighbour"}));
  std::string random_starts = "node";
  app.add_option("--random-starts", random_starts,
                 "with random:N, where starts lie: node (the start room's node) or room (anywhere "
                 "clear in the room, as "
                 "the authors' tasks)");
  app.add_flag("--no-pictures", no_pictures, "skip pictures/episode_N.png and episodes.png");
  app.add_flag("--traces", traces,
               "also write traces.csv: every step's pose, command, node and behaviours");
  CLI11_PARSE(app, argc, argv);
  const AgentRegistry registry = BuiltinAgents(models);
  try {
    maps_dirs.push_back(GNBENCH_DEMO_MAPS_DIR);
    const std::string yaml = FindAreaYaml(maps_dirs, area_name, "--area");
    const Area area = LoadArea(yaml);
    const StartPlacement starts = StartPlacementFromName(random_starts, "--random-starts");
    if (starts != StartPlacement::kNode && tasks_spec.rfind("random:", 0) != 0) {
      throw std::invalid_argument(
          "--random-starts: applies to --tasks random:N only, got --tasks " + tasks_spec);
    }
    std::vector<NavTask> tasks;
    std::shared_ptr<const CompiledScene> scene;
    if (tasks_spec == "authors") {
      const fs::path t = fs::path(yaml).parent_path() / (area_name + "_tasks.json");
      if (!fs::exists(t)) throw std::invalid_argument("--tasks authors: no " + t.string());
      tasks = AuthorsTasks(area, t.string());
    } else if (tasks_spec.rfind("random:", 0) == 0) {
      int n = 0;
      try {
        n = std::stoi(tasks_spec.substr(7));
      } catch (...) {
        throw std::invalid_argument("--tasks: random:N needs a count, got '" + tasks_spec + "'");
      }
      if (n < 1 || n > 100000)
        throw std::invalid_argument("--tasks: random:N needs 1 <= N <= 100000");
      RandomTaskFilter filter;
      filter.start = starts;
      if (difficulty == "I") filter.difficulty = Difficulty::kI;
      if (difficulty == "II") filter.difficulty = Difficulty::kII;
      if (difficulty == "III") filter.difficulty = Difficulty::kIII;
      // Only tasks that can run, drawn as the server draws a job's (a room node in a wall is
      // never a start).
      scene = CompiledScene::Compile(area);
      Sim check(scene);
      filter.runnable = [&](const NavTask& t) { return TaskProblem(area, check, t).empty(); };
      tasks = RandomTasks(area, n, seed, filter);
      tasks_spec = RandomTaskSpec(n, filter.start);
    } else {
      const std::string text = Slurp(tasks_spec);
      if (text.find("\"start_px\"") != std::string::npos) {
        tasks = AuthorsTasks(area, tasks_spec);
      } else {
        tasks = TasksFromJson(text, tasks_spec);
      }
    }
    if (tasks.empty()) throw std::invalid_argument("--tasks: the task list is empty");
    const MakeAgentFn make_agent = [&] { return registry.Make(agent); };
    make_agent();  // an unknown agent or unreadable weights fail before the scene is compiled
    if (!scene) scene = CompiledScene::Compile(area);
    SuiteOptions options;
    options.workers = workers;
    options.seed = seed;
    options.episode.max_steps = max_steps;
    options.episode.protocol = ProtocolFromName(protocol);
    const bool tty = isatty(2);
    const auto t0 = std::chrono::steady_clock::now();
    options.progress = [&](int done, int total, const EpisodeRecord& e) {
      const double el =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double eta = done ? el / done * (total - done) : 0;
      if (tty) {
        const int width = 30, filled = width * done / total;
        std::fprintf(stderr, "\r[%s%s] %d/%d  ETA %.0fs  ", std::string(filled, '#').c_str(),
                     std::string(width - filled, '.').c_str(), done, total, eta);
        if (done == total) std::fprintf(stderr, "\n");
      } else {
        std::fprintf(stderr, "episode %d/%d: task %d %s\n", done, total, e.task_id,
                     OutcomeName(e.outcome));
      }
    };
    const std::vector<EpisodeRecord> records = RunSuite({&area, scene}, tasks, make_agent, options);
    const RunSummary summary = Summarize(area, tasks, records);
    fs::create_directories(out_dir);
    Write(fs::path(out_dir) / "report.json",
          JsonReport(summary, tasks, records, seed, tasks_spec, protocol));
    Write(fs::path(out_dir) / "report.md", MarkdownReport(summary, tasks, records));
    Write(fs::path(out_dir) / "episodes.csv", CsvReport(tasks, records));
    Write(fs::path(out_dir) / "tasks.json", TasksToJson(tasks));
    Write(fs::path(out_dir) / "timings.json", TimingsJson(records));
    if (traces) Write(fs::path(out_dir) / "traces.csv", TraceCsv(area, records));
    if (!no_pictures) {
      const EpisodePainter painter(area);
      std::vector<RgbImage> pictures;
      fs::create_directories(fs::path(out_dir) / "pictures");
      for (size_t i = 0; i < tasks.size(); ++i) {
        if (records[i].outcome == Outcome::kNoPlan || records[i].outcome == Outcome::kInvalid)
          continue;
        pictures.push_back(painter.Paint(tasks[i], records[i]));
        WritePngRgb(
            (fs::path(out_dir) / "pictures" / ("episode_" + std::to_string(tasks[i].id) + ".png"))
                .string(),
            pictures.back());
      }
      WritePngRgb((fs::path(out_dir) / "episodes.png").string(), PictureGrid(pictures));
    }
    const auto sr = summary.success.value();
    const auto ceiling = summary.ceiling.value();
    std::printf(
        "%s on %s (%s protocol): %d episodes, success %s, plan completion %s, protocol ceiling "
        "%s\n",
        agent.c_str(), area.name.c_str(), protocol.c_str(), summary.episodes,
        sr ? (std::to_string(100 * *sr).substr(0, 5) + "%").c_str() : "-",
        summary.plan_completion()
            ? (std::to_string(100 * *summary.plan_completion()).substr(0, 5) + "%").c_str()
            : "-",
        ceiling ? (std::to_string(100 * *ceiling).substr(0, 5) + "%").c_str() : "-");
    std::printf("reports in %s\n", out_dir.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gnbench-eval: %s\n", e.what());
    return 2;
  }
  return 0;
}
