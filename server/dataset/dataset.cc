#include "server/dataset/dataset.h"

#include <atomic>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "server/agents/noisy_agent.h"
#include "server/dataset/npz_writer.h"
#include "server/eval/annotator.h"
#include "server/eval/behavior_annotator.h"
#include "server/eval/executor.h"
#include "server/sim/depth_renderer.h"

namespace gnbench {
namespace fs = std::filesystem;

namespace {

struct TrajectoryStats {
  std::string area;
  long frames = 0;
  long per_behavior[5] = {0, 0, 0, 0, 0};
  long unlabelled = 0, agreeing = 0, compared = 0, learner = 0;
};

// The episode of trajectory `index` and what it was labelled with. A plan the expert cannot keep
// (no plan-consistent path) gives no frames: the next draw.
struct Driven {
  EpisodeRecord rec;
  std::vector<bool> by_learner;  // per step, with --learner
  std::vector<Command> labels;   // the expert's command of each step
};

Driven DriveEpisode(const AreaScene& where, EpisodeExecutor& executor, int index,
                    const DatasetOptions& options) {
  const unsigned seed = EpisodeSeed(options.seed, index);
  EpisodeOptions eo;
  eo.protocol =
      EpisodeOptions::Protocol::kGnbenchNeighbour;  // as the committed models were collected
  RandomTaskFilter filter;
  filter.min_plan_nodes = options.min_plan_nodes;
  if (options.max_plan_nodes > 0) filter.max_plan_nodes = options.max_plan_nodes;
  filter.start = options.starts;
  Driven d;
  for (unsigned attempt = 0; attempt < 20 && d.rec.trace.empty(); ++attempt) {
    const unsigned s = seed + attempt * 7919u;
    NavTask task = RandomTasks(*where.area, 1, s, filter).front();
    task.id = index;
    ExpertOptions expert;
    expert.pursuit = options.pursuit;
    std::unique_ptr<LabellingAgent> agent;
    if (options.learner.empty()) {
      agent = std::make_unique<NoisyAgent>(std::make_unique<ExpertAgent>(expert));
    } else {
      agent = std::make_unique<RelabelAgent>(
          std::make_unique<ExpertAgent>(expert),
          options.registry->Make({options.learner, options.learner_models}), options.relabel);
    }
    d.rec = executor.Run(where, task, *agent, s, eo);
    d.labels = agent->labels();
    if (const auto* r = dynamic_cast<const RelabelAgent*>(agent.get()); r && !d.rec.trace.empty()) {
      d.by_learner = r->driven();
    }
  }
  return d;
}

// The arrays of one trajectory file (scripts/README.md).
struct Frames {
  size_t T = 0;
  int W = 0, H = 0;
  std::vector<uint16_t> depth;
  std::vector<double> pose;
  std::vector<float> cmd, label;
  std::vector<int32_t> node, edge, room;
  std::vector<int8_t> plan_behavior, behavior, driver;
  Frames(size_t t, int w, int h)
      : T(t),
        W(w),
        H(h),
        depth(t * w * h),
        pose(t * 3),
        cmd(t * 2),
        label(t * 2),
        node(t),
        edge(t),
        room(t),
        plan_behavior(t),
        behavior(t),
        driver(t, 0) {}
  void Write(const fs::path& path) const {
    NpzWriter npz;
    npz.Add("depth", depth, {T, static_cast<size_t>(H), static_cast<size_t>(W)});
    npz.Add("pose", pose, {T, 3});
    npz.Add("cmd", cmd, {T, 2});
    npz.Add("label", label, {T, 2});
    npz.Add("node", node, {T});
    npz.Add("edge", edge, {T});
    npz.Add("room", room, {T});
    npz.Add("plan_behavior", plan_behavior, {T});
    npz.Add("behavior", behavior, {T});
    npz.Add("driver", driver, {T});
    npz.Write(path.string());
  }
};

// The node of each pose under the dataset annotator's neighbour rule.
std::vector<int> AnnotateNodes(const NodeAnnotator& annotator, const std::vector<Pose2>& poses) {
  std::vector<int> nodes(poses.size());
  int previous = NodeAnnotator::kNone;
  for (size_t i = 0; i < poses.size(); ++i) {
    nodes[i] = annotator.AnnotateWithNeighbourRule(poses[i], previous);
    if (nodes[i] >= 0) previous = nodes[i];
  }
  return nodes;
}

TrajectoryStats WriteTrajectory(const AreaScene& where, EpisodeExecutor& executor,
                                RayCastRenderer& renderer, const NodeAnnotator& annotator,
                                int index, const DatasetOptions& options, const fs::path& path) {
  const Area& area = *where.area;
  const Driven d = DriveEpisode(where, executor, index, options);
  const size_t T = d.rec.trace.size();
  std::vector<Pose2> poses;
  for (const StepRecord& s : d.rec.trace) poses.push_back(s.pose);
  const std::vector<int> behaviors = AnnotateBehaviors(area, poses);
  const std::vector<int> nodes = AnnotateNodes(annotator, poses);
  const std::vector<int> edges = EdgesOfNodeSequence(area.topo, nodes);
  const int W = options.camera.width, H = options.camera.height;
  Frames f(T, W, H);
  DepthImage img;
  TrajectoryStats st;
  st.area = area.name;
  st.frames = static_cast<long>(T);
  for (size_t i = 0; i < T; ++i) {
    const StepRecord& s = d.rec.trace[i];
    renderer.Render(s.pose, img);
    const Grid<uint16_t> mm = DepthToMillimetres(img);
    std::copy(mm.data.begin(), mm.data.end(), f.depth.begin() + static_cast<long>(i * W * H));
    f.pose[3 * i] = s.pose.x;
    f.pose[3 * i + 1] = s.pose.y;
    f.pose[3 * i + 2] = s.pose.yaw;
    f.cmd[2 * i] = static_cast<float>(s.v);
    f.cmd[2 * i + 1] = static_cast<float>(s.w);
    f.label[2 * i] = static_cast<float>(d.labels[i].v);
    f.label[2 * i + 1] = static_cast<float>(d.labels[i].w);
    f.node[i] = nodes[i];
    f.edge[i] = edges[i];
    const Room* r = area.RoomAt({s.pose.x, s.pose.y});
    f.room[i] = r ? r->id : 0;
    f.plan_behavior[i] = static_cast<int8_t>(s.true_behavior);
    f.behavior[i] = static_cast<int8_t>(behaviors[i]);
    if (i < d.by_learner.size() && d.by_learner[i]) {
      f.driver[i] = 1;
      st.learner++;
    }
    if (behaviors[i] >= 0) {
      st.per_behavior[behaviors[i]]++;
    } else {
      st.unlabelled++;
    }
    if (behaviors[i] >= 0 && s.true_behavior >= 0) {
      st.compared++;
      st.agreeing += behaviors[i] == s.true_behavior;
    }
  }
  f.Write(path);
  return st;
}

}  // namespace

std::string DatasetSummary::ToText() const {
  static const char* names[5] = {"cf", "fd", "tl", "tr", "s"};
  std::ostringstream o;
  o << trajectories << " trajectories, " << frames << " frames ("
    << (trajectories ? frames / trajectories : 0) << " per trajectory)\n";
  o << "frames per behaviour (annotation heuristics):";
  for (int b = 0; b < 5; ++b) o << " " << names[b] << " " << frames_per_behavior[b];
  o << ", none " << frames_unlabelled << "\n";
  o << "heuristic behaviour equals the plan's on " << frames_agreeing << " of " << frames_compared
    << " frames\n";
  if (frames_learner > 0)
    o << "the learner drove " << frames_learner << " of " << frames << " frames\n";
  for (size_t i = 0; i < frames_per_area.size(); ++i) {
    o << "  " << frames_per_area[i].first << ": " << trajectories_per_area[i].second
      << " trajectories, " << frames_per_area[i].second << " frames\n";
  }
  return o.str();
}

namespace {

std::string TrajName(int i) {
  char name[32];
  std::snprintf(name, sizeof name, "traj_%05d.npz", i);
  return name;
}

// Everything of the manifest that does not depend on the trajectories written: the options and
// the areas, with zeros where the totals go (Manifest fills them in, keeping the keys' order).
nlohmann::ordered_json ManifestSpec(const std::vector<const Area*>& areas,
                                    const DatasetOptions& options) {
  nlohmann::ordered_json m;
  m["format"] = "gnbench-dataset 1";
  m["seed"] = options.seed;
  m["camera"] = {{"width", options.camera.width},
                 {"height", options.camera.height},
                 {"hfov_deg", options.camera.hfov_deg},
                 {"clip_m", options.camera.clip}};
  m["rate_hz"] = 5;
  if (options.learner.empty()) {
    m["collection"] = {{"driver", "expert with velocity noise"}};
  } else {
    m["collection"] = {{"driver", "relabelling"},
                       {"learner", options.learner},
                       {"learner_models", options.learner_models},
                       {"learner_share", options.relabel.learner_share},
                       {"block_steps", options.relabel.block_steps},
                       {"learner_frames", 0}};
  }
  m["collection"]["starts"] = StartPlacementName(options.starts);
  if (options.max_plan_nodes > 0) m["collection"]["max_plan_nodes"] = options.max_plan_nodes;
  // The expert's controller, whose commands are the labels: "pursuit" along the smoothed path
  // (segment tracking where pursuit would leave the plan), or "segments", segment tracking only.
  m["collection"]["expert"] = options.pursuit ? "pursuit" : "segments";
  m["behaviors"] = {"cf", "fd", "tl", "tr", "s"};
  m["areas"] = nlohmann::ordered_json::object();
  for (const Area* a : areas) {
    nlohmann::ordered_json nodes = nlohmann::ordered_json::array();
    for (const auto& n : a->topo.nodes) nodes.push_back(n.name);
    m["areas"][a->name] = {{"nodes", nodes}, {"trajectories", 0}, {"frames", 0}};
  }
  m["min_plan_nodes"] = options.min_plan_nodes;  // removed from the manifest; shards compare it
  return m;
}

nlohmann::ordered_json StatsJson(int index, const TrajectoryStats& t) {
  return {{"index", index},
          {"area", t.area},
          {"frames", t.frames},
          {"per_behavior",
           {t.per_behavior[0], t.per_behavior[1], t.per_behavior[2], t.per_behavior[3],
            t.per_behavior[4]}},
          {"unlabelled", t.unlabelled},
          {"agreeing", t.agreeing},
          {"compared", t.compared},
          {"learner", t.learner}};
}

TrajectoryStats StatsFromJson(const nlohmann::ordered_json& j) {
  TrajectoryStats t;
  t.area = j.at("area").get<std::string>();
  t.frames = j.at("frames").get<long>();
  for (int b = 0; b < 5; ++b) t.per_behavior[b] = j.at("per_behavior").at(b).get<long>();
  t.unlabelled = j.at("unlabelled").get<long>();
  t.agreeing = j.at("agreeing").get<long>();
  t.compared = j.at("compared").get<long>();
  t.learner = j.at("learner").get<long>();
  return t;
}

// The manifest of a whole dataset from its spec and every trajectory's figures, in index order.
nlohmann::ordered_json Manifest(nlohmann::ordered_json m, const std::vector<TrajectoryStats>& stats,
                                DatasetSummary* s) {
  std::map<std::string, std::pair<int, long>> per_area;
  nlohmann::ordered_json traj = nlohmann::ordered_json::array();
  for (size_t i = 0; i < stats.size(); ++i) {
    const TrajectoryStats& t = stats[i];
    s->trajectories++;
    s->frames += t.frames;
    for (int b = 0; b < 5; ++b) s->frames_per_behavior[b] += t.per_behavior[b];
    s->frames_unlabelled += t.unlabelled;
    s->frames_learner += t.learner;
    s->frames_agreeing += t.agreeing;
    s->frames_compared += t.compared;
    per_area[t.area].first++;
    per_area[t.area].second += t.frames;
    traj.push_back(
        {{"file", TrajName(static_cast<int>(i))}, {"area", t.area}, {"frames", t.frames}});
  }
  m.erase("min_plan_nodes");
  if (m["collection"].contains("learner_frames"))
    m["collection"]["learner_frames"] = s->frames_learner;
  for (auto& [name, a] : m["areas"].items()) {
    a["trajectories"] = per_area[name].first;
    a["frames"] = per_area[name].second;
    s->trajectories_per_area.emplace_back(name, per_area[name].first);
    s->frames_per_area.emplace_back(name, per_area[name].second);
  }
  m["trajectories"] = traj;
  m["frames"] = s->frames;
  m["frames_per_behavior"] = {{"cf", s->frames_per_behavior[0]}, {"fd", s->frames_per_behavior[1]},
                              {"tl", s->frames_per_behavior[2]}, {"tr", s->frames_per_behavior[3]},
                              {"s", s->frames_per_behavior[4]},  {"none", s->frames_unlabelled}};
  return m;
}

void WriteText(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + p.string());
  }
  fs::rename(tmp, p);
}

}  // namespace

DatasetSummary GenerateDataset(const std::vector<const Area*>& areas, const std::string& out_dir,
                               const DatasetOptions& options,
                               const std::function<void(int, int)>& progress) {
  if (areas.empty()) throw std::invalid_argument("--areas: none");
  if (options.trajectories < 1) throw std::invalid_argument("--trajectories: must be at least 1");
  if (const std::string e = options.camera.Validate(); !e.empty()) throw std::invalid_argument(e);
  if (!options.learner.empty() && !options.registry)
    throw std::invalid_argument("--learner: no agent registry");
  const Shard& shard = options.shard;
  if (const std::string e = shard.Validate(); !e.empty()) throw std::invalid_argument(e);
  fs::create_directories(out_dir);
  std::vector<std::shared_ptr<const CompiledScene>> scenes;
  for (const Area* a : areas) scenes.push_back(CompiledScene::Compile(*a));
  const auto [first, last] = shard.Range(options.trajectories);
  std::vector<TrajectoryStats> stats(options.trajectories);
  std::atomic<int> next{first}, done{0};
  std::mutex mu;
  std::exception_ptr failure;
  auto work = [&] {
    try {
      EpisodeExecutor executor(areas.size());
      std::vector<std::unique_ptr<RayCastRenderer>> renderers;
      std::vector<std::unique_ptr<NodeAnnotator>> annotators;
      for (size_t a = 0; a < areas.size(); ++a) {
        renderers.push_back(std::make_unique<RayCastRenderer>(scenes[a], options.camera));
        annotators.push_back(std::make_unique<NodeAnnotator>(*areas[a]));
      }
      for (int i = next++; i < last; i = next++) {
        const size_t a = static_cast<size_t>(i) % areas.size();
        stats[i] = WriteTrajectory({areas[a], scenes[a]}, executor, *renderers[a], *annotators[a],
                                   i, options, fs::path(out_dir) / TrajName(i));
        const int d = ++done;
        if (progress) {
          std::lock_guard<std::mutex> lock(mu);
          progress(d, last - first);
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu);
      if (!failure) failure = std::current_exception();
      next = last;
    }
  };
  std::vector<std::thread> threads;
  for (int k = 1; k < options.workers; ++k) threads.emplace_back(work);
  work();
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);

  DatasetSummary s;
  const nlohmann::ordered_json spec = ManifestSpec(areas, options);
  if (shard.count == 1) {
    WriteText(fs::path(out_dir) / "manifest.json", Manifest(spec, stats, &s).dump(1) + "\n");
    return s;
  }
  // A shard: its trajectories' figures and the spec; MergeDatasetShards writes the manifest.
  nlohmann::ordered_json j;
  j["format"] = "gnbench-dataset shard 1";
  j["shard"] = shard.index;
  j["of"] = shard.count;
  j["trajectories_total"] = options.trajectories;
  j["spec"] = spec;
  j["stats"] = nlohmann::ordered_json::array();
  std::vector<TrajectoryStats> mine;
  for (int i = first; i < last; ++i) {
    j["stats"].push_back(StatsJson(i, stats[i]));
    mine.push_back(stats[i]);
  }
  Manifest(spec, mine, &s);
  WriteText(fs::path(out_dir) / "shard.json", j.dump(1) + "\n");
  return s;
}

DatasetSummary MergeDatasetShards(const std::vector<std::string>& shard_dirs,
                                  const std::string& out_dir) {
  if (shard_dirs.empty()) throw std::invalid_argument("merge: no shard folders");
  nlohmann::ordered_json spec;
  int total = -1;
  std::string spec_from;
  std::vector<std::optional<TrajectoryStats>> stats;
  std::vector<std::string> from;  // the shard folder of each trajectory
  for (const std::string& dir : shard_dirs) {
    const fs::path p = fs::path(dir) / "shard.json";
    std::ifstream in(p);
    if (!in) throw std::invalid_argument("merge: " + p.string() + ": cannot read (not a shard?)");
    nlohmann::ordered_json j;
    try {
      j = nlohmann::ordered_json::parse(in);
      if (j.at("format") != "gnbench-dataset shard 1")
        throw std::invalid_argument("format is " + j.at("format").dump());
      const int t = j.at("trajectories_total").get<int>();
      if (total < 0) {
        total = t;
        spec = j.at("spec");
        spec_from = p.string();
        stats.resize(t);
        from.resize(t);
      } else if (t != total) {
        throw std::invalid_argument("trajectories_total is " + std::to_string(t) + ", " +
                                    spec_from + " has " + std::to_string(total));
      } else if (j.at("spec") != spec) {
        for (auto& [k, v] : j.at("spec").items()) {
          if (!spec.contains(k) || spec[k] != v)
            throw std::invalid_argument("spec field '" + k + "' is " + v.dump() + ", " + spec_from +
                                        " has " + (spec.contains(k) ? spec[k].dump() : "none"));
        }
        throw std::invalid_argument("spec differs from " + spec_from);
      }
      for (const auto& e : j.at("stats")) {
        const int i = e.at("index").get<int>();
        if (i < 0 || i >= total)
          throw std::invalid_argument("trajectory index " + std::to_string(i) + " out of range");
        if (stats[i])
          throw std::invalid_argument("trajectory " + std::to_string(i) + " is also in " + from[i] +
                                      " (a shard given twice?)");
        stats[i] = StatsFromJson(e);
        from[i] = dir;
        if (!fs::is_regular_file(fs::path(dir) / TrajName(i)))
          throw std::invalid_argument(TrajName(i) + " is missing");
      }
    } catch (const nlohmann::json::exception& e) {
      throw std::invalid_argument("merge: " + p.string() + ": " + e.what());
    } catch (const std::invalid_argument& e) {
      if (std::string(e.what()).rfind("merge: ", 0) == 0) throw;
      throw std::invalid_argument("merge: " + p.string() + ": " + e.what());
    }
  }
  std::string missing;
  int n_missing = 0;
  for (int i = 0; i < total; ++i) {
    if (stats[i]) continue;
    if (++n_missing <= 20) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
  }
  if (n_missing) {
    throw std::invalid_argument(
        "merge: " + std::to_string(n_missing) + " of " + std::to_string(total) +
        " trajectories are in no shard given: " + missing + (n_missing > 20 ? ", ..." : ""));
  }
  fs::create_directories(out_dir);
  std::vector<TrajectoryStats> all;
  for (int i = 0; i < total; ++i) {
    const fs::path src = fs::path(from[i]) / TrajName(i), dst = fs::path(out_dir) / TrajName(i);
    if (!fs::exists(dst) || !fs::equivalent(src, dst))
      fs::copy_file(src, dst, fs::copy_options::overwrite_existing);
    all.push_back(*stats[i]);
  }
  DatasetSummary s;
  WriteText(fs::path(out_dir) / "manifest.json", Manifest(spec, all, &s).dump(1) + "\n");
  return s;
}

}  // namespace gnbench
