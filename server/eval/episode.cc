#include "server/eval/episode.h"

#include <chrono>
#include <cmath>
#include <deque>
#include <stdexcept>

#include "server/area/tasks.h"

namespace gnbench {

const char* OutcomeName(Outcome o) {
  switch (o) {
    case Outcome::kSuccess: return "success";
    case Outcome::kDeviation: return "deviation";
    case Outcome::kCollision: return "collision";
    case Outcome::kStuck: return "stuck";
    case Outcome::kStepLimit: return "step limit";
    case Outcome::kNoConsistentPath: return "no plan-consistent path";
    case Outcome::kNoPlan: return "no plan";
    case Outcome::kInvalid: return "invalid task";
    case Outcome::kAgentFailure: return "agent failure";
  }
  return "?";
}

Outcome OutcomeFromName(const std::string& name) {
  for (Outcome o : {Outcome::kSuccess, Outcome::kDeviation, Outcome::kCollision, Outcome::kStuck, Outcome::kStepLimit,
                    Outcome::kNoConsistentPath, Outcome::kNoPlan, Outcome::kInvalid, Outcome::kAgentFailure}) {
    if (name == OutcomeName(o)) return o;
  }
  throw std::invalid_argument("unknown outcome '" + name + "'");
}

const char* ProtocolName(RunnerOptions::Protocol p) {
  return p == RunnerOptions::Protocol::kNeighbour ? "neighbour" : "authors";
}

EpisodeRunner::EpisodeRunner(std::shared_ptr<const CompiledScene> scene, const Area& area, const RunnerOptions& options)
    : area_(area), options_(options), annotator_(area), sim_(scene), scene_(scene), renderer_(scene, options.camera) {
  if (options.max_steps < 0) throw std::invalid_argument("step limit must be positive");
}

EpisodeRecord EpisodeRunner::Run(const NavTask& task, Agent& agent, unsigned seed) {
  const auto wall0 = std::chrono::steady_clock::now();
  EpisodeRecord rec;
  rec.task_id = task.id;
  rec.area = area_.name;
  rec.agent = agent.name();
  rec.plan_nodes = static_cast<int>(task.plan.size());
  rec.difficulty = TaskDifficulty(task);
  const ResolvedTask rt = ResolveTask(area_, task);
  if (!rt.error.empty()) {
    rec.outcome = task.plan.empty() && task.error.empty() ? Outcome::kNoPlan : Outcome::kInvalid;
    rec.reason = rt.error;
    return rec;
  }
  const Plan& plan = rt.plan;
  for (size_t i = 0; i < plan.edges.size(); ++i) rec.edges.push_back({plan.edges[i], plan.behaviors[i], false, false});
  std::vector<int> plan_index(area_.topo.nodes.size(), -1);
  for (size_t i = 0; i < plan.nodes.size(); ++i) plan_index[plan.nodes[i]] = static_cast<int>(i);
  try {
    sim_.Reset(task.start);
  } catch (const std::invalid_argument& e) {
    rec.outcome = Outcome::kInvalid;
    rec.reason = std::string("start ") + e.what();
    return rec;
  }
  const AgentNeeds needs = agent.needs();
  RayCastRenderer* renderer = &renderer_;
  if (needs.depth_width > 0 && needs.depth_height > 0 &&
      (needs.depth_width != options_.camera.width || needs.depth_height != options_.camera.height)) {
    CameraSpec cam = options_.camera;
    cam.width = needs.depth_width;
    cam.height = needs.depth_height;
    if (!agent_renderer_ || agent_renderer_->camera().width != cam.width || agent_renderer_->camera().height != cam.height) {
      agent_renderer_ = std::make_unique<RayCastRenderer>(scene_, cam);
    }
    renderer = agent_renderer_.get();
  }
  EpisodeContext ctx;
  ctx.area = &area_;
  ctx.plan = &plan;
  ctx.start_pose = task.start;
  ctx.start_node = rt.start_node;
  ctx.annotator = (needs.pose || needs.node) ? &annotator_ : nullptr;
  ctx.seed = seed;
  const bool neighbour = options_.protocol == RunnerOptions::Protocol::kNeighbour;
  ctx.neighbour_protocol = neighbour;
  using Clock = std::chrono::steady_clock;
  auto since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  auto t_phase = Clock::now();
  agent.Reset(ctx);
  rec.time_agent += since(t_phase);
  rec.consistent_path = agent.consistent_path_exists();

  const int limit = options_.max_steps > 0
                        ? options_.max_steps
                        : options_.base_steps + static_cast<int>(std::ceil(options_.steps_per_metre * plan.length_m));
  int last_valid = 0;
  int max_index = 0;
  Pose2 pose = task.start;
  int labelled = rt.start_node;  // neighbour protocol: the robot starts labelled at its start node
  auto annotate = [&](const Pose2& p) {
    if (!neighbour) return annotator_.Annotate(p);
    const int n = annotator_.AnnotateWithNeighbourRule(p, labelled);
    if (n == NodeAnnotator::kUnlabelled) return static_cast<int>(NodeAnnotator::kNone);
    if (n >= 0) labelled = n;
    return n;
  };
  int node = annotate(pose);
  std::deque<std::pair<double, double>> window;  // per step: distance, |turn|
  double window_dist = 0, window_turn = 0;
  DepthImage depth;
  const int goal = rt.goal_node;
  auto true_behavior = [&](int index) {
    return index + 1 < static_cast<int>(plan.nodes.size()) ? static_cast<int>(plan.behaviors[index]) : -1;
  };
  auto classify = [&](int n) -> bool {  // false when the episode ends
    if (n < 0) return true;
    if (plan_index[n] < 0) {
      rec.outcome = Outcome::kDeviation;
      rec.reason = "deviated at node " + area_.topo.nodes[n].name;
      return false;
    }
    last_valid = plan_index[n];
    max_index = std::max(max_index, last_valid);
    if (n == goal) {
      rec.outcome = Outcome::kSuccess;
      rec.reason = "reached " + area_.topo.nodes[n].name;
      return false;
    }
    return true;
  };
  // The start pose is not judged: the robot is told its start node, and the authors' start
  // headings (the first edge's plus up to 20 degrees, or more where the start node is not the
  // room's) can face an off-plan node before the first command. From the first step on, every
  // pose is.
  bool running = true;
  if (node >= 0 && plan_index[node] >= 0) running = classify(node);
  if (running && rec.consistent_path == false) {  // the agent knows it cannot keep the plan
    rec.outcome = Outcome::kNoConsistentPath;
    rec.reason = "no path keeps the annotator on the plan (" + agent.name() + ")";
    running = false;
  }
  int step = 0;
  for (; running; ++step) {
    if (step >= limit) {
      rec.outcome = Outcome::kStepLimit;
      rec.reason = "step limit of " + std::to_string(limit) + " reached";
      break;
    }
    Observation obs;
    obs.step = step;
    if (needs.depth || options_.always_render) {
      t_phase = Clock::now();
      renderer->Render(pose, depth);
      rec.time_render += since(t_phase);
      if (needs.depth) obs.depth = &depth;
    }
    if (needs.pose) obs.pose = pose;
    if (needs.node) obs.node = node;
    t_phase = Clock::now();
    const Action a = agent.Act(obs);
    rec.time_agent += since(t_phase);
    if (!a.failure.empty()) {
      rec.outcome = Outcome::kAgentFailure;
      rec.reason = a.failure;
      break;
    }
    if (!std::isfinite(a.v) || !std::isfinite(a.w)) {
      rec.outcome = Outcome::kInvalid;
      rec.reason = "agent returned a non-finite command";
      break;
    }
    if (options_.keep_trace) {
      rec.trace.push_back({step, pose, a.v, a.w, node, last_valid, a.behavior, true_behavior(last_valid),
                           a.has_label ? a.label_v : a.v, a.has_label ? a.label_w : a.w, a.node_estimate,
                           a.edge_estimate});
    }
    t_phase = Clock::now();
    const StepResult r = sim_.Step(a.v, a.w);
    rec.time_physics += since(t_phase);
    const double d = std::hypot(r.pose.x - pose.x, r.pose.y - pose.y);
    const double turn = std::abs(WrapAngle(r.pose.yaw - pose.yaw));
    rec.path_length += d;
    pose = r.pose;
    rec.sim_time = r.time;
    if (r.collided) {
      rec.outcome = Outcome::kCollision;
      rec.reason = r.left_map ? "left the map" : std::string("collision with ") + ObstacleName(r.hit);
      ++step;
      break;
    }
    t_phase = Clock::now();
    node = annotate(pose);
    rec.time_annotate += since(t_phase);
    if (!classify(node)) {
      ++step;
      break;
    }
    window.emplace_back(d, turn);
    window_dist += d;
    window_turn += turn;
    if (static_cast<int>(window.size()) > options_.stuck_window) {
      window_dist -= window.front().first;
      window_turn -= window.front().second;
      window.pop_front();
    }
    if (static_cast<int>(window.size()) == options_.stuck_window && window_dist < options_.stuck_distance &&
        window_turn < options_.stuck_turn) {
      rec.outcome = Outcome::kStuck;
      rec.reason = "stuck: moved " + std::to_string(window_dist).substr(0, 4) + " m in the last " +
                   std::to_string(options_.stuck_window) + " steps";
      ++step;
      break;
    }
  }
  rec.steps = step;
  rec.last_valid_index = last_valid;
  rec.max_index = max_index;
  rec.plan_completion = static_cast<double>(last_valid + 1) / plan.nodes.size();
  // Per-edge outcomes: edges before the farthest plan node reached succeeded; the edge leaving it
  // was attempted and failed (unless the episode succeeded).
  for (int i = 0; i < static_cast<int>(rec.edges.size()); ++i) {
    rec.edges[i].attempted = i <= max_index;
    rec.edges[i].succeeded = i < max_index;
  }
  rec.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return rec;
}

}  // namespace gnbench
