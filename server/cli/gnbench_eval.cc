// gnbench-eval: run a task suite with an agent and write the paper's reports, without the server.
//
//   gnbench-eval --maps DIR --area area_3 --agent expert --tasks authors --seed 1 --workers 2 --out
//   DIR
//   --tasks authors | random:N | FILE (an authors' area_X_tasks.json, or a gnbench task list)
//   --shard I/N: only the I-th of N parts of the task list (by position), into a shard folder
//   gnbench-eval merge --out DIR SHARD_DIR...: the shards' reports, byte-identical to one run
// Exit codes: 0 success, 2 bad input (message on stderr).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "proto/gnbench.pb.h"
#include "server/agents/builtin.h"
#include "server/area/bundle.h"
#include "server/cli/eval_replays.h"
#include "server/common/file_io.h"
#include "server/eval/executor.h"
#include "server/eval/plots.h"
#include "server/eval/report.h"
#include "server/eval/shard.h"
#include "server/eval/task_check.h"
#include "server/jobs/episode_codec.h"
#include "server/leaderboard/suite.h"

namespace fs = std::filesystem;
using namespace gnbench;

namespace {

void Write(const fs::path& p, const std::string& s) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << s;
    if (!out) throw std::runtime_error("cannot write " + p.string());
  }
  fs::rename(tmp, p);  // never a half-written report
}

// Every report of a run: report.json, report.md, episodes.csv, tasks.json, timings.json, traces
// and pictures. One function for a run and a merge of shards, so the two write the same bytes.
RunSummary WriteReports(const std::string& out_dir, const Area& area,
                        const std::vector<NavTask>& tasks,
                        const std::vector<EpisodeRecord>& records, unsigned seed,
                        const std::string& tasks_spec, const std::string& protocol,
                        const std::string& contacts, bool pictures, bool traces) {
  const RunSummary summary = Summarize(area, tasks, records);
  fs::create_directories(out_dir);
  Write(fs::path(out_dir) / "report.json",
        JsonReport(summary, tasks, records, seed, tasks_spec, protocol, contacts));
  Write(fs::path(out_dir) / "report.md", MarkdownReport(summary, tasks, records));
  Write(fs::path(out_dir) / "episodes.csv", CsvReport(tasks, records));
  Write(fs::path(out_dir) / "tasks.json", TasksToJson(tasks));
  Write(fs::path(out_dir) / "timings.json", TimingsJson(records));
  if (traces) Write(fs::path(out_dir) / "traces.csv", TraceCsv(area, records));
  if (pictures) {
    const EpisodePainter painter(area);
    std::vector<RgbImage> painted;
    fs::create_directories(fs::path(out_dir) / "pictures");
    for (size_t i = 0; i < tasks.size(); ++i) {
      if (records[i].outcome == Outcome::kNoPlan || records[i].outcome == Outcome::kInvalid)
        continue;
      painted.push_back(painter.Paint(tasks[i], records[i]));
      WritePngRgb(
          (fs::path(out_dir) / "pictures" / ("episode_" + std::to_string(tasks[i].id) + ".png"))
              .string(),
          painted.back());
    }
    WritePngRgb((fs::path(out_dir) / "episodes.png").string(), PictureGrid(painted));
  }
  return summary;
}

// A shard folder: shard.json (what must agree across shards, in `spec`), tasks.json (the whole
// list) and episodes.pb (this shard's records, traces included, by task position).
void WriteShard(const std::string& out_dir, const Shard& shard, const nlohmann::ordered_json& spec,
                const std::string& yaml, const std::vector<NavTask>& tasks,
                const std::vector<EpisodeRecord>& records, int first) {
  fs::create_directories(out_dir);
  proto::EpisodeShard episodes;
  for (size_t i = 0; i < records.size(); ++i)
    *episodes.add_episodes() = EncodeEpisode(records[i], first + static_cast<int>(i));
  std::string bytes;
  if (!episodes.SerializeToString(&bytes)) throw std::runtime_error("cannot encode the episodes");
  Write(fs::path(out_dir) / "episodes.pb", bytes);
  Write(fs::path(out_dir) / "tasks.json", TasksToJson(tasks));
  nlohmann::ordered_json j;
  j["format"] = "gnbench-eval shard 1";
  j["shard"] = shard.index;
  j["of"] = shard.count;
  j["first"] = first;
  j["last"] = first + static_cast<int>(records.size());
  j["area_yaml"] = fs::absolute(yaml).string();
  j["spec"] = spec;
  Write(fs::path(out_dir) / "shard.json", j.dump(1) + "\n");
}

nlohmann::ordered_json ReadJsonFile(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::invalid_argument(p.string() + ": cannot read (not a gnbench-eval shard?)");
  try {
    return nlohmann::ordered_json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(p.string() + ": " + e.what());
  }
}

// The shards of one run as they are read: the first's spec, area and tasks, and each task
// position's result with the shard it came from.
struct Shards {
  nlohmann::ordered_json spec;
  std::string spec_from, yaml, tasks_text;
  std::vector<std::optional<proto::EpisodeResult>> results;
  std::vector<std::string> from;
};

// One shard's spec (the first's, or checked against it) and episodes.
void ReadShard(const std::string& dir, const nlohmann::ordered_json& j, const fs::path& p,
               Shards& sh) {
  if (j.at("format") != "gnbench-eval shard 1")
    throw std::invalid_argument("format is " + j.at("format").dump());
  const nlohmann::ordered_json& s = j.at("spec");
  if (sh.spec_from.empty()) {
    sh.spec = s;
    sh.spec_from = p.string();
    sh.yaml = j.at("area_yaml").get<std::string>();
    sh.tasks_text = ReadFile(fs::path(dir) / "tasks.json");
    sh.results.resize(sh.spec.at("tasks").get<size_t>());
    sh.from.resize(sh.results.size());
  } else {
    for (auto& [k, v] : sh.spec.items()) {
      if (!s.contains(k) || s.at(k) != v) {
        throw std::invalid_argument("field '" + k + "' is " +
                                    (s.contains(k) ? s.at(k).dump() : "missing") + ", " +
                                    sh.spec_from + " has " + v.dump() + ": not one run's shards");
      }
    }
  }
  std::string bytes = ReadFile(fs::path(dir) / "episodes.pb");
  proto::EpisodeShard episodes;
  if (!episodes.ParseFromString(bytes)) throw std::invalid_argument("episodes.pb does not parse");
  for (proto::EpisodeResult& r : *episodes.mutable_episodes()) {
    const int i = r.index();
    if (i < 0 || i >= static_cast<int>(sh.results.size()))
      throw std::invalid_argument("episode at task position " + std::to_string(i) +
                                  " is beyond the " + std::to_string(sh.results.size()) + " tasks");
    if (sh.results[i]) {
      throw std::invalid_argument("task position " + std::to_string(i) + " is also in " +
                                  sh.from[i] + " (doubled)");
    }
    sh.results[i] = std::move(r);
    sh.from[i] = dir;
  }
}

Shards ReadShards(const std::vector<std::string>& shard_dirs) {
  Shards sh;
  for (const std::string& dir : shard_dirs) {
    const fs::path p = fs::path(dir) / "shard.json";
    const nlohmann::ordered_json j = ReadJsonFile(p);
    try {
      ReadShard(dir, j, p, sh);
    } catch (const nlohmann::json::exception& e) {
      throw std::invalid_argument("merge: " + p.string() + ": " + e.what());
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("merge: " + p.string() + ": " + e.what());
    }
  }
  return sh;
}

// The records by task position; every position must be in some shard.
std::vector<EpisodeRecord> Records(const Shards& sh, const std::vector<NavTask>& tasks) {
  std::vector<EpisodeRecord> records;
  std::string missing;
  int n_missing = 0;
  for (size_t i = 0; i < sh.results.size(); ++i) {
    if (!sh.results[i]) {
      if (++n_missing <= 20)
        missing +=
            (missing.empty() ? "" : ", ") + std::to_string(i < tasks.size() ? tasks[i].id : i);
      continue;
    }
    records.push_back(DecodeEpisode(*sh.results[i]));
  }
  if (n_missing) {
    throw std::invalid_argument("merge: " + std::to_string(n_missing) + " of " +
                                std::to_string(sh.results.size()) +
                                " tasks are in no shard given (task ids " + missing +
                                (n_missing > 20 ? ", ..." : "") + ")");
  }
  return records;
}

// gnbench-eval merge: checks the shards are of one run and cover its tasks exactly once, then
// writes the reports as the unsharded run does.
int Merge(const std::vector<std::string>& shard_dirs, const std::string& out_dir,
          std::vector<std::string> maps_dirs, bool pictures, bool traces) {
  const Shards sh = ReadShards(shard_dirs);
  const nlohmann::ordered_json& spec = sh.spec;
  std::string yaml = sh.yaml;
  const std::string area_name = spec.at("area").get<std::string>();
  if (!maps_dirs.empty()) {
    maps_dirs.push_back(GNBENCH_DEMO_MAPS_DIR);
    yaml = FindAreaYaml(maps_dirs, area_name, "--maps");
  }
  const Area area = LoadArea(yaml);
  if (FilesDigest(BundleFiles(area, yaml)) != spec.at("area_digest")) {
    throw std::invalid_argument("merge: " + yaml + ": the area's files differ from those the " +
                                "shards ran on (area_digest of " + sh.spec_from + ")");
  }
  std::vector<NavTask> tasks = TasksFromJson(sh.tasks_text, sh.spec_from + " tasks.json");
  {  // a list's ids are its positions; the run's tasks keep the ids they had
    const auto j = nlohmann::json::parse(sh.tasks_text);
    for (size_t i = 0; i < tasks.size(); ++i) tasks[i].id = j["tasks"][i].value("id", tasks[i].id);
  }
  const std::vector<EpisodeRecord> records = Records(sh, tasks);
  const std::string protocol = spec.at("protocol").get<std::string>();
  const std::string contacts =  // shards written before the field ran with fatal contacts
      spec.value("contacts", std::string("fatal"));
  const RunSummary summary =
      WriteReports(out_dir, area, tasks, records, spec.at("seed").get<unsigned>(),
                   spec.at("tasks_spec").get<std::string>(), protocol, contacts, pictures, traces);
  std::printf("merged %zu shards: %d episodes of %s, reports in %s\n", shard_dirs.size(),
              summary.episodes, area.name.c_str(), out_dir.c_str());
  return 0;
}

// gnbench-eval's flags (the merge subcommand's apart).
struct EvalFlags {
  std::vector<std::string> maps_dirs;
  std::string area_name = "demo", agent = "expert", tasks_spec = "authors", out_dir, difficulty;
  unsigned seed = 0;
  int workers = 1, max_steps = 0;
  bool no_pictures = false, traces = false, video = false, html = false;
  double video_speed = 1.0;
  std::string protocol = "authors", models = DefaultModelsDir();
  std::string contacts;  // empty: the protocol's default
  std::string shard_text, random_starts = "node";
  // The contact rule the run uses: --contacts, else the protocol's.
  ContactRule Contacts() const {
    return contacts.empty() ? DefaultContacts(ProtocolFromName(protocol))
                            : ContactRuleFromName(contacts);
  }
  std::vector<std::string> shard_dirs, merge_maps;
  std::string merge_out;
  bool merge_no_pictures = false, merge_traces = false;
  CLI::App* Add(CLI::App& app);  // returns the merge subcommand
};

CLI::App* EvalFlags::Add(CLI::App& app) {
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
  app.add_option("--out", out_dir,
                 "output folder for report.json, report.md, episodes.csv (required); with --shard "
                 "the shard folder");
  app.add_option("--shard", shard_text,
                 "I/N: run only the I-th of N parts of the task list (by position; e.g. "
                 "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT) into a shard folder for merge");
  CLI::App* merge = app.add_subcommand(
      "merge", "merge the shard folders of one --shard run: reports byte-identical to one run");
  merge->add_option("--out", merge_out, "output folder")->required();
  merge->add_option("--maps", merge_maps,
                    "where the area's bundle is now (default: the path the shards recorded)");
  merge->add_flag("--no-pictures", merge_no_pictures, "skip the pictures");
  merge->add_flag("--traces", merge_traces, "also write traces.csv");
  merge->add_option("shards", shard_dirs, "the shard folders, every I of one N")->required();
  app.add_option("--protocol", protocol,
                 "authors (the authors' evaluation code, the default), neighbour (authors plus the "
                 "dataset annotator's neighbour rule), gnbench (exact rooms, the start unjudged, "
                 "gnbench's stuck rule) or gnbench_neighbour")
      ->check(CLI::IsMember({"authors", "neighbour", "gnbench", "gnbench_neighbour"}));
  app.add_option("--contacts", contacts,
                 "fatal (the first touch ends the episode as a collision) or physical (MuJoCo's "
                 "solver blocks the robot; the stuck rule ends a pinned one); default: physical "
                 "under authors and neighbour, fatal under gnbench and gnbench_neighbour")
      ->check(CLI::IsMember({"fatal", "physical"}));
  app.add_option("--random-starts", random_starts,
                 "with random:N, where starts lie: node (the start room's node) or room (anywhere "
                 "clear in the room, as "
                 "the authors' tasks)");
  app.add_flag("--no-pictures", no_pictures, "skip pictures/episode_N.png and episodes.png");
  app.add_flag("--traces", traces,
               "also write traces.csv: every step's pose, command, node and behaviours");
  app.add_flag("--video", video,
               "also write videos/episode_N.mp4: H.264 films of the map, depth and plan, a frame "
               "a step");
  app.add_option("--video-speed", video_speed,
                 "the films play S times faster than real time (5 fps), with the same frames")
      ->check(CLI::Range(0.01, 1000.0));
  app.add_flag("--html", html,
               "also write index.html: the run's replays, offline (no server, no network)");
  return merge;
}

// The task list --tasks names (random tasks drawn as the server draws a job's: a room node in a
// wall is never a start); `scene` is compiled when drawing them needed it.
std::vector<NavTask> LoadTasks(EvalFlags& f, const Area& area, const std::string& yaml,
                               std::shared_ptr<const CompiledScene>* scene) {
  const StartPlacement starts = StartPlacementFromName(f.random_starts, "--random-starts");
  if (starts != StartPlacement::kNode && f.tasks_spec.rfind("random:", 0) != 0) {
    throw std::invalid_argument("--random-starts: applies to --tasks random:N only, got --tasks " +
                                f.tasks_spec);
  }
  std::vector<NavTask> tasks;
  if (f.tasks_spec == "authors") {
    const fs::path t = fs::path(yaml).parent_path() / (f.area_name + "_tasks.json");
    if (!fs::exists(t)) throw std::invalid_argument("--tasks authors: no " + t.string());
    tasks = AuthorsTasks(area, t.string());
  } else if (f.tasks_spec.rfind("random:", 0) == 0) {
    int n = 0;
    try {
      n = std::stoi(f.tasks_spec.substr(7));
    } catch (...) {
      throw std::invalid_argument("--tasks: random:N needs a count, got '" + f.tasks_spec + "'");
    }
    if (n < 1 || n > 100000)
      throw std::invalid_argument("--tasks: random:N needs 1 <= N <= 100000");
    RandomTaskFilter filter;
    filter.start = starts;
    if (f.difficulty == "I") filter.difficulty = Difficulty::kI;
    if (f.difficulty == "II") filter.difficulty = Difficulty::kII;
    if (f.difficulty == "III") filter.difficulty = Difficulty::kIII;
    // Only tasks that can run, drawn as the server draws a job's (a room node in a wall is
    // never a start).
    *scene = CompiledScene::Compile(area);
    Sim check(*scene);
    filter.runnable = [&](const NavTask& t) { return TaskProblem(area, check, t).empty(); };
    tasks = RandomTasks(area, n, f.seed, filter);
    f.tasks_spec = RandomTaskSpec(n, filter.start);
  } else {
    std::string text;
    try {
      text = ReadFile(f.tasks_spec);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--tasks: ") + e.what());
    }
    if (text.find("\"start_px\"") != std::string::npos) {
      tasks = AuthorsTasks(area, f.tasks_spec);
    } else {
      tasks = TasksFromJson(text, f.tasks_spec);
    }
  }
  return tasks;
}

// What every shard of one run agrees on.
nlohmann::ordered_json ShardSpec(const EvalFlags& f, const Area& area, const std::string& yaml,
                                 const std::vector<NavTask>& tasks) {
  nlohmann::ordered_json shard_spec;
  shard_spec["area"] = area.name;
  shard_spec["area_digest"] = FilesDigest(BundleFiles(area, yaml));
  shard_spec["agent"] = f.agent;
  shard_spec["models_digest"] = FolderDigest(f.models);
  shard_spec["tasks_spec"] = f.tasks_spec;
  shard_spec["tasks_digest"] = Sha256Hex({TasksToJson(tasks)});
  shard_spec["tasks"] = tasks.size();
  shard_spec["seed"] = f.seed;
  shard_spec["protocol"] = f.protocol;
  shard_spec["contacts"] = ContactRuleName(f.Contacts());
  shard_spec["max_steps"] = f.max_steps;
  return shard_spec;
}

// A progress bar on a terminal, a line per episode otherwise.
std::function<void(int, int, const EpisodeRecord&)> Progress() {
  const bool tty = isatty(2);
  const auto t0 = std::chrono::steady_clock::now();
  return [tty, t0](int done, int total, const EpisodeRecord& e) {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
}

void PrintSummary(const EvalFlags& f, const Area& area, const RunSummary& summary) {
  const auto sr = summary.success.value();
  const auto ceiling = summary.ceiling.value();
  std::printf(
      "%s on %s (%s protocol): %d episodes, success %s, plan completion %s, protocol ceiling "
      "%s\n",
      f.agent.c_str(), area.name.c_str(), f.protocol.c_str(), summary.episodes,
      sr ? (std::to_string(100 * *sr).substr(0, 5) + "%").c_str() : "-",
      summary.plan_completion()
          ? (std::to_string(100 * *summary.plan_completion()).substr(0, 5) + "%").c_str()
          : "-",
      ceiling ? (std::to_string(100 * *ceiling).substr(0, 5) + "%").c_str() : "-");
  std::printf("reports in %s\n", f.out_dir.c_str());
}

int RunEval(EvalFlags& f, const AgentRegistry& registry) {
  f.maps_dirs.push_back(GNBENCH_DEMO_MAPS_DIR);
  const std::string yaml = FindAreaYaml(f.maps_dirs, f.area_name, "--area");
  const Area area = LoadArea(yaml);
  std::shared_ptr<const CompiledScene> scene;
  std::vector<NavTask> tasks = LoadTasks(f, area, yaml, &scene);
  if (tasks.empty()) throw std::invalid_argument("--tasks: the task list is empty");
  const MakeAgentFn make_agent = [&] { return registry.Make(f.agent); };
  make_agent();  // an unknown agent or unreadable weights fail before the scene is compiled
  if (!scene) scene = CompiledScene::Compile(area);
  SuiteOptions options;
  options.workers = f.workers;
  options.seed = f.seed;
  options.episode.max_steps = f.max_steps;
  options.episode.protocol = ProtocolFromName(f.protocol);
  options.episode.contacts = f.Contacts();
  Shard shard;
  if (!f.shard_text.empty()) shard = Shard::Parse(f.shard_text);
  const auto [first, last] = shard.Range(static_cast<int>(tasks.size()));
  nlohmann::ordered_json shard_spec;
  if (shard.count > 1) shard_spec = ShardSpec(f, area, yaml, tasks);
  const std::vector<NavTask> all_tasks = tasks;
  tasks = std::vector<NavTask>(all_tasks.begin() + first, all_tasks.begin() + last);
  options.progress = Progress();
  const std::vector<EpisodeRecord> records = RunSuite({&area, scene}, tasks, make_agent, options);
  if (shard.count > 1) {
    WriteShard(f.out_dir, shard, shard_spec, yaml, all_tasks, records, first);
    std::printf("%s on %s: shard %d/%d, tasks %d to %d of %zu, written to %s\n", f.agent.c_str(),
                area.name.c_str(), shard.index, shard.count, first, last - 1, all_tasks.size(),
                f.out_dir.c_str());
    return 0;
  }
  const RunSummary summary =
      WriteReports(f.out_dir, area, tasks, records, f.seed, f.tasks_spec, f.protocol,
                   ContactRuleName(f.Contacts()), !f.no_pictures, f.traces);
  PrintSummary(f, area, summary);
  WriteReplays(f.out_dir, area, scene, tasks, records,
               ReplayOutputs{f.video, f.video_speed, f.html, f.workers});
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gnbench-eval: run a navigation task suite and report the paper's metrics"};
  EvalFlags f;
  CLI::App* merge = f.Add(app);
  CLI11_PARSE(app, argc, argv);
  if (merge->parsed()) {
    try {
      return Merge(f.shard_dirs, f.merge_out, f.merge_maps, !f.merge_no_pictures, f.merge_traces);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "gnbench-eval: %s\n", e.what());
      return 2;
    }
  }
  if (f.out_dir.empty()) {
    std::fprintf(stderr, "gnbench-eval: --out is required\n");
    return 2;
  }
  const AgentRegistry registry = BuiltinAgents(f.models);
  try {
    return RunEval(f, registry);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gnbench-eval: %s\n", e.what());
    return 2;
  }
}
