// gnbench-dataset: behaviour-cloning data from the expert with velocity-noise injection (format
// in server/dataset/dataset.h and scripts/README.md).
//
//   gnbench-dataset --maps DIR --areas area_1,area_5b,area_6 --trajectories N --seed S --out DIR
//                   [--workers K] [--width 80 --height 60] [--learner gtl --learner-share 0.5]
//                   [--starts room] [--max-plan-nodes N] [--shard I/N]
//   gnbench-dataset merge --out DIR SHARD_DIR...   (the shards of one --shard run: every I once)
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <sstream>
#include <thread>

#include "server/agents/builtin.h"
#include "server/area/bundle.h"
#include "server/dataset/dataset.h"

namespace fs = std::filesystem;
using namespace gnbench;

namespace {

struct DatasetFlags {
  std::vector<std::string> maps;
  std::string areas_text = "demo", out, shard_text;
  std::string models = DefaultModelsDir();
  std::string starts = "node", expert = "pursuit";
  std::vector<std::string> shard_dirs;  // merge
  std::string merge_out;
  DatasetOptions options;
};

// The flags; the merge subcommand's returned.
CLI::App* AddFlags(CLI::App& app, DatasetFlags& f) {
  f.options.workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  app.add_option("--maps", f.maps,
                 "folder of area_X.yaml bundles (repeatable; the demo area is always there)");
  app.add_option("--areas", f.areas_text, "comma-separated area names");
  app.add_option("--trajectories", f.options.trajectories, "trajectories in all")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--seed", f.options.seed, "seed of plans and noise");
  app.add_option("--workers", f.options.workers, "writer threads")->check(CLI::Range(1, 256));
  app.add_option("--width", f.options.camera.width, "depth image width")
      ->check(CLI::Range(1, 4096));
  app.add_option("--height", f.options.camera.height, "depth image height")
      ->check(CLI::Range(1, 4096));
  app.add_option("--out", f.out, "output folder (required)");
  app.add_option("--shard", f.shard_text,
                 "I/N: only the I-th of N parts of the trajectories (by index; e.g. "
                 "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT), for gnbench-dataset merge");
  CLI::App* merge = app.add_subcommand(
      "merge",
      "merge the shard folders of one --shard run into one dataset, file for file the "
      "unsharded one");
  merge->add_option("--out", f.merge_out, "output folder")->required();
  merge->add_option("shards", f.shard_dirs, "the shard folders")->required();
  app.add_option("--learner", f.options.learner,
                 "relabelling (DAgger): this agent (e.g. gtl, with the weights of --models) "
                 "drives a share of each episode, the expert labels every frame");
  app.add_option("--learner-share", f.options.relabel.learner_share,
                 "share of 2 s blocks the learner drives")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--max-plan-nodes", f.options.max_plan_nodes,
                 "plans of at most N nodes (default: any length); short plans are mostly leaving "
                 "and entering rooms")
      ->check(CLI::Range(f.options.min_plan_nodes, 1000000));
  app.add_option("--models", f.models,
                 "with --learner: the folder of its weight files (default: $GNBENCH_MODELS, else "
                 "models/compact)");
  app.add_option("--starts", f.starts,
                 "where trajectories start: node (the start room's node) or room (a clear cell "
                 "anywhere in the start "
                 "room, as the authors' tasks)");
  app.add_option("--expert", f.expert,
                 "the expert's controller: pursuit (where it keeps the plan, else segment "
                 "tracking) or segments "
                 "(segment tracking only, a stop at every bend; as gnbench-dataset collected "
                 "before pursuit)")
      ->check(CLI::IsMember({"pursuit", "segments"}));
  return merge;
}

int RunMerge(const DatasetFlags& f) {
  try {
    const DatasetSummary s = MergeDatasetShards(f.shard_dirs, f.merge_out);
    std::printf("%s", s.ToText().c_str());
    std::printf("merged %zu shards into %s\n", f.shard_dirs.size(), f.merge_out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gnbench-dataset: %s\n", e.what());
    return 2;
  }
  return 0;
}

// Progress on stderr: a bar on a terminal, else a line every 5 %.
std::function<void(int, int)> ProgressLine() {
  const bool tty = isatty(2);
  const auto t0 = std::chrono::steady_clock::now();
  return [tty, t0](int done, int total) {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double eta = el / done * (total - done);
    if (tty) {
      const int w = 30, f = w * done / total;
      std::fprintf(stderr, "\r[%s%s] %d/%d trajectories  ETA %.0fs  ", std::string(f, '#').c_str(),
                   std::string(w - f, '.').c_str(), done, total, eta);
      if (done == total) std::fprintf(stderr, "\n");
    } else if (done == total || done % std::max(1, total / 20) == 0) {
      std::fprintf(stderr, "%d/%d trajectories, %.0f s, ETA %.0f s\n", done, total, el, eta);
    }
  };
}

int RunGenerate(const DatasetFlags& f) {
  DatasetOptions options = f.options;
  if (f.out.empty()) {
    std::fprintf(stderr, "gnbench-dataset: --out is required\n");
    return 2;
  }
  options.pursuit = f.expert == "pursuit";
  try {
    options.starts = StartPlacementFromName(f.starts, "--starts");
    if (!f.shard_text.empty()) options.shard = Shard::Parse(f.shard_text);
    std::vector<std::string> maps = f.maps;
    maps.push_back(GNBENCH_DEMO_MAPS_DIR);
    const AgentRegistry registry = BuiltinAgents(f.models);
    options.registry = &registry;
    if (!options.learner.empty()) {
      options.learner_models = f.models;
      registry.Make(
          {options.learner,
           f.models});  // an unknown name or unreadable weights fail here, before any work
    }
    std::vector<Area> loaded;
    std::vector<std::string> names;
    std::stringstream ss(f.areas_text);
    for (std::string n; std::getline(ss, n, ',');) {
      if (!n.empty()) names.push_back(n);
    }
    loaded.reserve(names.size());
    for (const auto& n : names) loaded.push_back(LoadArea(FindAreaYaml(maps, n, "--areas")));
    std::vector<const Area*> areas;
    for (const Area& a : loaded) areas.push_back(&a);
    const DatasetSummary s = GenerateDataset(areas, f.out, options, ProgressLine());
    std::printf("%s", s.ToText().c_str());
    std::printf("written to %s (%s, traj_*.npz)\n", f.out.c_str(),
                options.shard.count > 1 ? "shard.json" : "manifest.json");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gnbench-dataset: %s\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gnbench-dataset: behaviour-cloning data from the noisy expert"};
  DatasetFlags f;
  CLI::App* merge = AddFlags(app, f);
  CLI11_PARSE(app, argc, argv);
  return merge->parsed() ? RunMerge(f) : RunGenerate(f);
}
