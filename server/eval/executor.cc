#include "server/eval/executor.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "server/area/tasks.h"
#include "server/eval/stuck.h"

namespace gnbench {

unsigned EpisodeSeed(unsigned run_seed, int task_id) {
  return run_seed * 1000003u + static_cast<unsigned>(task_id);
}

namespace {

bool SameCamera(const CameraSpec& a, const CameraSpec& b) {
  return a.width == b.width && a.height == b.height && a.hfov_deg == b.hfov_deg && a.clip == b.clip;
}

// The judge of one episode: the plan's nodes in order, the farthest reached, and the verdict of
// each annotated node.
class PlanJudge {
 public:
  PlanJudge(const Area& area, const Plan& plan, int goal) : area_(area), goal_(goal) {
    plan_index_.assign(area.topo.nodes.size(), -1);
    for (size_t i = 0; i < plan.nodes.size(); ++i) {
      plan_index_[plan.nodes[i]] = static_cast<int>(i);
    }
  }
  bool OnPlan(int node) const { return node >= 0 && plan_index_[node] >= 0; }
  // False when node `n` ends the episode (a deviation or the goal), with the outcome in `rec`.
  bool Judge(int n, EpisodeRecord& rec) {
    if (n < 0) return true;
    if (plan_index_[n] < 0) {
      rec.outcome = Outcome::kDeviation;
      rec.reason = "deviated at node " + area_.topo.nodes[n].name;
      return false;
    }
    last_valid_ = plan_index_[n];
    max_index_ = std::max(max_index_, last_valid_);
    if (n == goal_) {
      rec.outcome = Outcome::kSuccess;
      rec.reason = "reached " + area_.topo.nodes[n].name;
      return false;
    }
    return true;
  }
  int last_valid() const { return last_valid_; }
  int max_index() const { return max_index_; }

 private:
  const Area& area_;
  int goal_;
  std::vector<int> plan_index_;
  int last_valid_ = 0, max_index_ = 0;
};

}  // namespace

struct EpisodeExecutor::AreaState {
  AreaState(const AreaScene& w)
      : where(w),
        annotator(*w.area, RoomRule::kExactRoom),
        prefix_annotator(*w.area, RoomRule::kNamePrefix),
        sim(w.scene) {}
  AreaScene where;
  NodeAnnotator annotator;         // gnbench's rooms
  NodeAnnotator prefix_annotator;  // the authors' rooms
  Sim sim;
  std::unique_ptr<RayCastRenderer> renderer;        // at the options' camera
  std::unique_ptr<RayCastRenderer> agent_renderer;  // at the size the agent asked for
  RayCastRenderer& RendererFor(const CameraSpec& camera, std::unique_ptr<RayCastRenderer>& slot) {
    if (!slot || !SameCamera(slot->camera(), camera)) {
      slot = std::make_unique<RayCastRenderer>(where.scene, camera);
    }
    return *slot;
  }
};

EpisodeExecutor::EpisodeExecutor(size_t cached_areas)
    : cached_areas_(std::max<size_t>(1, cached_areas)) {}
EpisodeExecutor::~EpisodeExecutor() = default;

EpisodeExecutor::AreaState& EpisodeExecutor::StateFor(const AreaScene& where) {
  for (auto it = states_.begin(); it != states_.end(); ++it) {
    if ((*it)->where.area == where.area && (*it)->where.scene == where.scene) {
      states_.splice(states_.begin(), states_, it);
      return *states_.front();
    }
  }
  states_.push_front(std::make_unique<AreaState>(where));
  if (states_.size() > cached_areas_) states_.pop_back();
  return *states_.front();
}

EpisodeRecord EpisodeExecutor::Run(const AreaScene& where, const NavTask& task, Agent& agent,
                                   unsigned seed, const EpisodeOptions& options) {
  if (!where.area || !where.scene) throw std::invalid_argument("episode: no area or scene");
  if (options.max_steps < 0) throw std::invalid_argument("step limit must be positive");
  using Clock = std::chrono::steady_clock;
  const auto wall0 = Clock::now();
  const Area& area = *where.area;
  AreaState& state = StateFor(where);
  EpisodeRecord rec;
  rec.task_id = task.id;
  rec.area = area.name;
  rec.agent = agent.name();
  rec.plan_nodes = static_cast<int>(task.plan.size());
  rec.difficulty = TaskDifficulty(task);
  const ResolvedTask rt = ResolveTask(area, task);
  if (!rt.error.empty()) {
    rec.outcome = task.plan.empty() && task.error.empty() ? Outcome::kNoPlan : Outcome::kInvalid;
    rec.reason = rt.error;
    return rec;
  }
  const Plan& plan = rt.plan;
  for (size_t i = 0; i < plan.edges.size(); ++i) {
    rec.edges.push_back({plan.edges[i], plan.behaviors[i], false, false});
  }
  try {
    state.sim.Reset(task.start);
  } catch (const std::invalid_argument& e) {
    rec.outcome = Outcome::kInvalid;
    rec.reason = std::string("start ") + e.what();
    return rec;
  }
  const AgentNeeds needs = agent.needs();
  RayCastRenderer* renderer = &state.RendererFor(options.camera, state.renderer);
  if (needs.depth_width > 0 && needs.depth_height > 0 &&
      (needs.depth_width != options.camera.width || needs.depth_height != options.camera.height)) {
    CameraSpec cam = options.camera;
    cam.width = needs.depth_width;
    cam.height = needs.depth_height;
    renderer = &state.RendererFor(cam, state.agent_renderer);
  }
  const ProtocolRules rules = RulesOf(options.protocol);
  const NodeAnnotator& annotator =
      rules.name_prefix_rooms ? state.prefix_annotator : state.annotator;
  EpisodeContext ctx;
  ctx.area = &area;
  ctx.plan = &plan;
  ctx.start_pose = task.start;
  ctx.start_node = rt.start_node;
  ctx.annotator = (needs.pose || needs.node) ? &annotator : nullptr;
  ctx.seed = seed;
  const bool neighbour = rules.neighbour_rule;
  ctx.neighbour_protocol = neighbour;
  ctx.start_judged = rules.judge_start;
  auto since = [](Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  };
  auto t_phase = Clock::now();
  agent.Reset(ctx);
  rec.time_agent += since(t_phase);
  if (const auto* f = dynamic_cast<const PlanFeasibility*>(&agent)) {
    rec.consistent_path = f->consistent_path_exists();
  }

  const int limit = options.max_steps > 0
                        ? options.max_steps
                        : options.base_steps +
                              static_cast<int>(std::ceil(options.steps_per_metre * plan.length_m));
  PlanJudge judge(area, plan, rt.goal_node);
  SummedStuck stuck(options.stuck_window, options.stuck_distance, options.stuck_turn);
  AuthorsStuck stuck_poses(options.stuck_window, options.stuck_distance, options.stuck_turn);
  Pose2 pose = task.start;
  int labelled = rt.start_node;  // neighbour rule: the robot starts labelled at its start node
  // The authors' last valid node exists (their room fallback is allowed) once a pose was on the
  // plan.
  bool had_valid = false;
  auto annotate = [&](const Pose2& p) {
    int n = neighbour ? annotator.AnnotateWithNeighbourRule(p, labelled, had_valid)
                      : annotator.Annotate(p, had_valid);
    if (n == NodeAnnotator::kUnlabelled) n = NodeAnnotator::kNone;
    if (neighbour && n >= 0) labelled = n;
    if (judge.OnPlan(n)) had_valid = true;
    return n;
  };
  int node = annotate(pose);
  DepthImage depth;
  auto true_behavior = [&](int index) {
    return index + 1 < static_cast<int>(plan.nodes.size()) ? static_cast<int>(plan.behaviors[index])
                                                           : -1;
  };
  // The authors' code judges the start pose like any other (one loop turn later, before any
  // command has moved the robot): a start annotated off the plan is a deviation at once. gnbench's
  // protocols do not judge it: the robot is told its start node, and the authors' start headings
  // (the first edge's plus up to 20 degrees, or more where the start node is not the room's) can
  // face an off-plan node before the first command. From the first step on, every pose is judged.
  bool running = true;
  if (rules.judge_start || judge.OnPlan(node)) running = judge.Judge(node, rec);
  if (rules.authors_stuck) stuck_poses.Add(pose);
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
    if (needs.depth || options.always_render) {
      t_phase = Clock::now();
      renderer->Render(pose, depth);
      rec.time_render += since(t_phase);
      if (needs.depth) obs.depth = &depth;
    }
    if (needs.pose) obs.pose = pose;
    if (needs.node) obs.node = node;
    t_phase = Clock::now();
    Action a;
    try {
      a = agent.Act(obs);
    } catch (const AgentFailure& e) {
      rec.outcome = Outcome::kAgentFailure;
      rec.reason = e.what();
      break;
    }
    rec.time_agent += since(t_phase);
    if (!std::isfinite(a.v) || !std::isfinite(a.w)) {
      char what[96];
      std::snprintf(what, sizeof(what), "invalid action: v = %g, w = %g (not finite)", a.v, a.w);
      rec.outcome = Outcome::kInvalidAction;
      rec.reason = what;
      break;
    }
    if (options.keep_trace) {
      rec.trace.push_back({step, pose, a.v, a.w, node, judge.last_valid(), a.behavior,
                           true_behavior(judge.last_valid()), a.node_estimate, a.edge_estimate});
    }
    t_phase = Clock::now();
    const StepResult r = state.sim.Step(a.v, a.w);
    rec.time_physics += since(t_phase);
    const double d = std::hypot(r.pose.x - pose.x, r.pose.y - pose.y);
    const double turn = std::abs(WrapAngle(r.pose.yaw - pose.yaw));
    rec.path_length += d;
    pose = r.pose;
    rec.sim_time = r.time;
    if (r.collided) {
      rec.outcome = Outcome::kCollision;
      rec.reason =
          r.left_map ? "left the map" : std::string("collision with ") + ObstacleName(r.hit);
      ++step;
      break;
    }
    t_phase = Clock::now();
    node = annotate(pose);
    rec.time_annotate += since(t_phase);
    if (!judge.Judge(node, rec)) {
      ++step;
      break;
    }
    if (rules.authors_stuck ? stuck_poses.Add(pose) : stuck.Add(d, turn)) {
      rec.outcome = Outcome::kStuck;
      rec.reason = rules.authors_stuck
                       ? "stuck: " + std::to_string(stuck_poses.distance()).substr(0, 4) +
                             " m from its pose of " + std::to_string(options.stuck_window - 1) +
                             " steps before"
                       : "stuck: moved " + std::to_string(stuck.driven()).substr(0, 4) +
                             " m in the last " + std::to_string(options.stuck_window) + " steps";
      ++step;
      break;
    }
  }
  rec.steps = step;
  rec.end_pose = pose;
  rec.end_node = rec.outcome == Outcome::kCollision ? NodeAnnotator::kNone : node;
  rec.last_valid_index = judge.last_valid();
  rec.max_index = judge.max_index();
  // The authors' plan completion is 0 when no pose was ever on the plan (no last valid node).
  rec.plan_completion = rules.judge_start && !had_valid
                            ? 0.0
                            : static_cast<double>(judge.last_valid() + 1) / plan.nodes.size();
  // Per-edge outcomes: edges before the farthest plan node reached succeeded; the edge leaving it
  // was attempted and failed (unless the episode succeeded).
  for (int i = 0; i < static_cast<int>(rec.edges.size()); ++i) {
    rec.edges[i].attempted = i <= judge.max_index();
    rec.edges[i].succeeded = i < judge.max_index();
  }
  rec.wall_time = std::chrono::duration<double>(Clock::now() - wall0).count();
  return rec;
}

std::vector<EpisodeRecord> RunSuite(const AreaScene& where, const std::vector<NavTask>& tasks,
                                    const MakeAgentFn& make_agent, const SuiteOptions& options) {
  if (options.workers < 1) throw std::invalid_argument("workers must be at least 1");
  make_agent();  // an unknown agent or unreadable weights fail here, before any thread starts
  std::vector<EpisodeRecord> records(tasks.size());
  std::atomic<size_t> next{0};
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&]() {
    try {
      EpisodeExecutor executor;
      std::unique_ptr<Agent> agent = make_agent();
      for (size_t i = next++; i < tasks.size(); i = next++) {
        records[i] = executor.Run(where, tasks[i], *agent, EpisodeSeed(options.seed, tasks[i].id),
                                  options.episode);
        const int d = ++done;
        if (options.progress) {
          std::lock_guard<std::mutex> lock(progress_mutex);
          options.progress(d, static_cast<int>(tasks.size()), records[i]);
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next = tasks.size();
    }
  };
  const int k = std::min<int>(options.workers, std::max<size_t>(1, tasks.size()));
  std::vector<std::thread> threads;
  for (int i = 1; i < k; ++i) threads.emplace_back(work);
  work();
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  return records;
}

}  // namespace gnbench
