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
#include <sstream>
#include <thread>

#include "server/agents/builtin.h"
#include "server/area/bundle.h"
#include "server/dataset/dataset.h"

namespace fs = std::filesystem;
using namespace gnbench;

int main(int argc, char** argv) {
  CLI::App app{"gnbench-dataset: behaviour-cloning data from the noisy expert"};
  std::vector<std::string> maps;
  std::string areas_text = "demo", out;
  DatasetOptions options;
  options.workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  app.add_option("--maps", maps,
                 "folder of area_X.yaml bundles (repeatable; the demo area is always there)");
  app.add_option("--areas", areas_text, "comma-separated area names");
  app.add_option("--trajectories", options.trajectories, "trajectories in all")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--seed", options.seed, "seed of plans and noise");
  app.add_option("--workers", options.workers, "writer threads")->check(CLI::Range(1, 256));
  app.add_option("--width", options.camera.width, "depth image width")->check(CLI::Range(1, 4096));
  app.add_option("--height", options.camera.height, "depth image height")
      ->check(CLI::Range(1, 4096));
  app.add_option("--out", out, "output folder (required)");
  std::string shard_text;
  app.add_option("--shard", shard_text,
                 "I/N: only the I-th of N parts of the trajectories (by index; e.g. "
                 "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT), for gnbench-dataset merge");
  CLI::App* merge = app.add_subcommand(
      "merge",
      "merge the shard folders of one --shard run into one dataset, file for file the "
      "unsharded one");
  std::vector<std::string> shard_dirs;
  std::string merge_out;
  merge->add_option("--out", merge_out, "output folder")->required();
  merge->add_option("shards", shard_dirs, "the shard folders")->required();
  app.add_option("--learner", options.learner,
                 "relabelling (DAgger): this agent (e.g. gtl, with the weights of --models) "
                 "drives a share of each episode, the expert labels every frame");
  app.add_option("--learner-share", options.relabel.learner_share,
                 "share of 2 s blocks the learner drives")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--max-plan-nodes", options.max_plan_nodes,
                 "plans of at most N nodes (default: any length); short plans are mostly leaving "
                 "and entering rooms")
      ->check(CLI::Range(options.min_plan_nodes, 1000000));
  std::string models = DefaultModelsDir();
  app.add_option("--models", models,
                 "with --learner: the folder of its weight files (default: $GNBENCH_MODELS, else "
                 "models/compact)");
  std::string starts = "node";
  app.add_option("--starts", starts,
                 "where trajectories start: node (the start room's node) or room (a clear cell "
                 "anywhere in the start "
                 "room, as the authors' tasks)");
  std::string expert = "pursuit";
  app.add_option("--expert", expert,
                 "the expert's controller: pursuit (where it keeps the plan, else segment "
                 "tracking) or segments "
                 "(segment tracking only, a stop at every bend; as gnbench-dataset collected "
                 "before pursuit)")
      ->check(CLI::IsMember({"pursuit", "segments"}));
  CLI11_PARSE(app, argc, argv);
  if (merge->parsed()) {
    try {
      const DatasetSummary s = MergeDatasetShards(shard_dirs, merge_out);
      std::printf("%s", s.ToText().c_str());
      std::printf("merged %zu shards into %s\n", shard_dirs.size(), merge_out.c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "gnbench-dataset: %s\n", e.what());
      return 2;
    }
    return 0;
  }
  if (out.empty()) {
    std::fprintf(stderr, "gnbench-dataset: --out is required\n");
    return 2;
  }
  options.pursuit = expert == "pursuit";
  try {
    options.starts = StartPlacementFromName(starts, "--starts");
    if (!shard_text.empty()) options.shard = Shard::Parse(shard_text);
    maps.push_back(GNBENCH_DEMO_MAPS_DIR);
    const AgentRegistry registry = BuiltinAgents(models);
    options.registry = &registry;
    if (!options.learner.empty()) {
      options.learner_models = models;
      registry.Make({options.learner,
                     models});  // an unknown name or unreadable weights fail here, before any work
    }
    std::vector<Area> loaded;
    std::vector<std::string> names;
    std::stringstream ss(areas_text);
    for (std::string n; std::getline(ss, n, ',');) {
      if (!n.empty()) names.push_back(n);
    }
    loaded.reserve(names.size());
    for (const auto& n : names) loaded.push_back(LoadArea(FindAreaYaml(maps, n, "--areas")));
    std::vector<const Area*> areas;
    for (const Area& a : loaded) areas.push_back(&a);
    const bool tty = isatty(2);
    const auto t0 = std::chrono::steady_clock::now();
    const DatasetSummary s = GenerateDataset(areas, out, options, [&](int done, int total) {
      const double el =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double eta = el / done * (total - done);
      if (tty) {
        const int w = 30, f = w * done / total;
        std::fprintf(stderr, "\r[%s%s] %d/%d trajectories  ETA %.0fs  ",
                     std::string(f, '#').c_str(), std::string(w - f, '.').c_str(), done, total,
                     eta);
        if (done == total) std::fprintf(stderr, "\n");
      } else if (done == total || done % std::max(1, total / 20) == 0) {
        std::fprintf(stderr, "%d/%d trajectories, %.0f s, ETA %.0f s\n", done, total, el, eta);
      }
    });
    std::printf("%s", s.ToText().c_str());
    std::printf("written to %s (%s, traj_*.npz)\n", out.c_str(),
                options.shard.count > 1 ? "shard.json" : "manifest.json");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gnbench-dataset: %s\n", e.what());
    return 2;
  }
  return 0;
}
