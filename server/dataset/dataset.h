#pragma once
// Behaviour-cloning data: the expert follows sampled plans with the paper's velocity-noise
// injection; every 5 Hz frame keeps the depth image, pose, executed command, the expert's
// noise-free command (the label), the node and edge of the dataset annotator (neighbour rule),
// the room, and the behaviour both from the plan and from the paper's annotation heuristics.
//
// With a learner (relabelling), `cmd` is whoever drove that frame and `driver` says who.
//
// On disk (docs in scripts/README.md): DIR/manifest.json and DIR/traj_NNNNN.npz, one per
// trajectory, each a numpy .npz (deflate) holding
//   depth          uint16 [T, H, W]  millimetres, z-depth clipped at 3.5 m
//   pose           float64 [T, 3]    x, y, yaw before the frame's command
//   cmd            float32 [T, 2]    executed (v, w), with the noise
//   label          float32 [T, 2]    the expert's (v, w): what the networks learn
//   node, edge     int32 [T]         dataset annotator's node / edge index (-1: none, -2:
//   unlabelled) room           int32 [T]         semantic room id (0: none) plan_behavior  int8 [T]
//   behaviour of the plan edge the robot is on (-1: none) behavior       int8 [T]          the
//   annotation heuristics' behaviour (-1: none) driver         int8 [T]          0: the expert with
//   noise drove the frame, 1: the learner
// Behaviours: 0 cf, 1 fd, 2 tl, 3 tr, 4 s.
#include <functional>
#include <string>
#include <vector>

#include "server/agents/registry.h"
#include "server/agents/relabel_agent.h"
#include "server/area/area.h"
#include "server/eval/shard.h"
#include "server/eval/task.h"
#include "server/sim/camera.h"

namespace gnbench {

struct DatasetOptions {
  int trajectories = 10;
  unsigned seed = 0;
  int workers = 1;
  CameraSpec camera;  // default 80 x 60 (the compact profile's input)
  int min_plan_nodes = 3;
  // Plans of at most this many nodes (0: no limit). Short plans spend their frames leaving the
  // start room and entering the goal room (find door, the turns) rather than following corridors.
  int max_plan_nodes = 0;
  // Where trajectories start: the start room's node, or anywhere clear in the start room as the
  // authors' evaluation tasks do (server/eval/task.h).
  StartPlacement starts = StartPlacement::kNode;
  // The expert's controller (server/expert/expert_agent.h): pursuit where it keeps the plan (the
  // default), or segment tracking only (the controller before pursuit, with a stop at every bend
  // of the path; scripts/train collects the DAgger experiment's data with it).
  bool pursuit = true;
  // Empty: the expert drives with the paper's velocity noise. Else an agent name of `registry`
  // (e.g. "gtl"): relabelling (DAgger, server/agents/relabel_agent.h), the learner drives a share
  // of each episode and the expert labels every frame. `learner_models` (the learner's models
  // folder) is recorded in the manifest.
  std::string learner;
  std::string learner_models;
  const AgentRegistry* registry = nullptr;  // needed with a learner
  RelabelOptions relabel;
  // Of `trajectories`, only this shard's (trajectory i keeps the seed of i); the folder then has
  // shard.json in place of manifest.json, for MergeDatasetShards.
  Shard shard;
  DatasetOptions() {
    camera.width = 80;
    camera.height = 60;
  }
};

struct DatasetSummary {
  int trajectories = 0;
  long frames = 0;
  long frames_per_behavior[5] = {0, 0, 0, 0, 0};
  long frames_unlabelled = 0;  // no behaviour from the heuristics
  long frames_learner = 0;     // relabelling: frames whose command was the learner's
  long frames_agreeing = 0;    // heuristic behaviour equals the plan's (where both exist)
  long frames_compared = 0;
  std::vector<std::pair<std::string, long>> frames_per_area;
  std::vector<std::pair<std::string, int>> trajectories_per_area;
  std::string ToText() const;
};

// Writes `options.trajectories` trajectories over `areas` in turn (trajectory i on area
// i mod n, its plan and noise seeded by (seed, i)), with `options.workers` threads; the files do
// not depend on the number of workers. `progress(done, total)` after each trajectory.
DatasetSummary GenerateDataset(const std::vector<const Area*>& areas, const std::string& out_dir,
                               const DatasetOptions& options,
                               const std::function<void(int, int)>& progress = {});

// Merges the shard folders of one dataset (gnbench-dataset --shard I/N, every I once) into
// `out_dir`: the trajectory files copied and the manifest written, file for file what one
// unsharded run writes. Throws std::invalid_argument naming the shard and the field that differs,
// or the trajectories that are missing or given twice.
DatasetSummary MergeDatasetShards(const std::vector<std::string>& shard_dirs,
                                  const std::string& out_dir);

}  // namespace gnbench
