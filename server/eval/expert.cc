#include "server/eval/expert.h"

#include <ceres/ceres.h>
#include <ceres/cubic_interpolation.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <unordered_map>

#include "server/area/tasks.h"
#include "server/sim/robot.h"

namespace gnbench {
namespace {

constexpr int16_t kMixed = -4;

// 16 lattice moves (row, col), counter-clockwise from +x (col up is -row).
constexpr int kMoves[16][2] = {{0, 1},  {-1, 2}, {-1, 1}, {-2, 1}, {-1, 0}, {-2, -1}, {-1, -1}, {-1, -2},
                               {0, -1}, {1, -2}, {1, -1}, {2, -1}, {1, 0},  {2, 1},   {1, 1},   {1, 2}};

int NearestHeading(double yaw) {
  int best = 0;
  double best_d = 1e9;
  for (int k = 0; k < 16; ++k) {
    const double d = std::abs(WrapAngle(yaw - PlanConsistentSearch::HeadingOf(k)));
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return best;
}

}  // namespace

double PlanConsistentSearch::HeadingOf(int k) { return std::atan2(-kMoves[k][0], kMoves[k][1]); }

PlanConsistentSearch::PlanConsistentSearch(const Area& area, const NodeAnnotator& annotator,
                                           const PathSearchOptions& options)
    : area_(area), annotator_(annotator), options_(options) {
  const int s = options.lattice_step;
  rows_ = (area.rows + s - 1) / s;
  cols_ = (area.cols + s - 1) / s;
  free_.assign(static_cast<size_t>(rows_) * cols_, 0);
  clearance_.assign(free_.size(), 0.f);
  for (int a = 0; a < rows_; ++a) {
    for (int b = 0; b < cols_; ++b) {
      const float c = area.clearance.at(a * s, b * s);
      clearance_[static_cast<size_t>(a) * cols_ + b] = c;
      free_[static_cast<size_t>(a) * cols_ + b] = c >= options.clearance;
    }
  }
  annotation_.assign(free_.size() * 16, -3);
  margin_lo_.assign(free_.size() * 16, -3);
  margin_hi_.assign(free_.size() * 16, -3);
  moves_.assign(free_.size() * 16, MoveNodes{});
}

std::pair<int, int> PlanConsistentSearch::MarginAnnotations(int lattice, int k) {
  const size_t i = static_cast<size_t>(lattice) * 16 + k;
  if (margin_lo_[i] == -3) {
    const int s = options_.lattice_step;
    const Eigen::Vector2d w = area_.PixelToWorld((lattice / cols_) * s, (lattice % cols_) * s);
    margin_lo_[i] = static_cast<int16_t>(annotator_.Annotate({w.x(), w.y(), HeadingOf(k) - options_.heading_margin}));
    margin_hi_[i] = static_cast<int16_t>(annotator_.Annotate({w.x(), w.y(), HeadingOf(k) + options_.heading_margin}));
  }
  return {margin_lo_[i], margin_hi_[i]};
}

PathSearchResult PlanConsistentSearch::Find(const Plan& plan, const Pose2& start) {
  PathSearchResult r = FindWithMargin(plan, start, true);
  if (r.found) {
    r.robust = true;
    return r;
  }
  const int first = r.expansions;
  r = FindWithMargin(plan, start, false);
  r.expansions += first;
  return r;
}

int PlanConsistentSearch::Annotation(int lattice, int k) {
  int16_t& a = annotation_[static_cast<size_t>(lattice) * 16 + k];
  if (a == -3) {
    const int s = options_.lattice_step;
    const Eigen::Vector2d w = area_.PixelToWorld((lattice / cols_) * s, (lattice % cols_) * s);
    a = static_cast<int16_t>(annotator_.Annotate({w.x(), w.y(), HeadingOf(k)}));
  }
  return a;
}

const PlanConsistentSearch::MoveNodes& PlanConsistentSearch::Move(int lattice, int k) {
  MoveNodes& mv = moves_[static_cast<size_t>(lattice) * 16 + k];
  if (mv.computed) return mv;
  mv.computed = true;
  const int s = options_.lattice_step;
  const int a = lattice / cols_, b = lattice % cols_;
  const double h = HeadingOf(k);
  const Eigen::Vector2d normal(-std::sin(h), std::cos(h));
  auto add = [](std::array<int16_t, 4>& set, int n) {
    for (int16_t& x : set) {
      if (x == n) return;
      if (x == -3) {
        x = static_cast<int16_t>(n);
        return;
      }
    }
    set[3] = kMixed;
  };
  for (double t : {0.25, 0.5, 0.75}) {
    const Eigen::Vector2d w = area_.PixelToWorld((a + t * kMoves[k][0]) * s, (b + t * kMoves[k][1]) * s);
    const int n = annotator_.Annotate({w.x(), w.y(), h});
    add(mv.plain, n);
    add(mv.robust, n);
    for (double dh : {-options_.heading_margin, options_.heading_margin}) {
      add(mv.robust, annotator_.Annotate({w.x(), w.y(), h + dh}));
    }
    for (double off : {-0.03, 0.03}) {
      const Eigen::Vector2d q = w + off * normal;
      add(mv.robust, annotator_.Annotate({q.x(), q.y(), h}));
    }
  }
  return mv;
}

PathSearchResult PlanConsistentSearch::FindWithMargin(const Plan& plan, const Pose2& start, bool margin) {
  PathSearchResult result;
  const TopoMap& topo = area_.topo;
  std::vector<int> plan_index(topo.nodes.size(), -1);
  for (size_t i = 0; i < plan.nodes.size(); ++i) plan_index[plan.nodes[i]] = static_cast<int>(i);
  const int goal = plan.nodes.back();
  const Eigen::Vector2d goal_pos = topo.nodes[goal].world;
  const int s = options_.lattice_step;
  const bool neighbour = options_.neighbour_rule;
  const int P = neighbour ? static_cast<int>(plan.nodes.size()) : 1;  // label states
  // The protocol as a transition on the last labelled plan index p (authors: p is unused).
  // Returns the new p, or -1 when annotation n ends the episode as a deviation.
  auto adjacent = [&](int a, int b) { return a == b || topo.FindEdge(a, b) >= 0 || topo.FindEdge(b, a) >= 0; };
  auto step = [&](int p, int n) -> int {
    if (n < 0) return p;
    if (!neighbour) return plan_index[n] >= 0 ? 0 : -1;
    if (!adjacent(plan.nodes[p], n)) return p;  // unlabelled under the neighbour rule
    return plan_index[n] >= 0 ? plan_index[n] : -1;
  };
  auto set_ok = [&](int p, const std::array<int16_t, 4>& set) {
    for (int16_t n : set) {
      if (n == kMixed) return false;
      if (n != -3 && step(p, n) < 0) return false;
    }
    return true;
  };
  // A state's annotation, with the margin when asked: the new p, or -1.
  auto enter = [&](int p, int lattice, int k) -> int {
    const int q = step(p, Annotation(lattice, k));
    if (q < 0 || !margin) return q;
    const auto [lo, hi] = MarginAnnotations(lattice, k);
    if (step(p, lo) < 0 || step(p, hi) < 0) return -1;
    return q;
  };
  // Start: the free lattice point nearest the start pose.
  const Pixel sp = area_.WorldToPixel({start.x, start.y});
  int start_lattice = -1;
  double best = 1e9;
  for (int da = -3; da <= 3; ++da) {
    for (int db = -3; db <= 3; ++db) {
      const int a = sp.row / s + da, b = sp.col / s + db;
      if (a < 0 || b < 0 || a >= rows_ || b >= cols_ || !free_[static_cast<size_t>(a) * cols_ + b]) continue;
      const Eigen::Vector2d w = area_.PixelToWorld(a * s, b * s);
      const double d = (w - Eigen::Vector2d(start.x, start.y)).norm();
      if (d < best) {
        best = d;
        start_lattice = a * cols_ + b;
      }
    }
  }
  if (start_lattice < 0) return result;
  // Costs and parents: dense for the authors' protocol, hashed over (state, p) for the neighbour
  // rule.
  const bool dense = P == 1;
  // Dense buffers live across searches (one per worker); only the entries a search touched are
  // reset at its start.
  std::vector<float>& dense_cost = dense_cost_;
  std::vector<long long>& dense_parent = dense_parent_;
  if (dense && dense_cost.size() != free_.size() * 16) {
    dense_cost.assign(free_.size() * 16, std::numeric_limits<float>::infinity());
    dense_parent.assign(free_.size() * 16, -1);
    touched_.clear();
  }
  for (long long id : touched_) {
    dense_cost[id] = std::numeric_limits<float>::infinity();
    dense_parent[id] = -1;
  }
  touched_.clear();
  std::unordered_map<long long, std::pair<float, long long>> sparse;
  auto key = [&](int state, int p) { return static_cast<long long>(state) * P + p; };
  auto cost_of = [&](long long id) {
    if (dense) return dense_cost[id];
    auto it = sparse.find(id);
    return it == sparse.end() ? std::numeric_limits<float>::infinity() : it->second.first;
  };
  auto set_cost = [&](long long id, float c, long long parent) {
    if (dense) {
      if (!std::isfinite(dense_cost[id])) touched_.push_back(id);
      dense_cost[id] = c;
      dense_parent[id] = parent;
    } else {
      sparse[id] = {c, parent};
    }
  };
  auto parent_of = [&](long long id) { return dense ? dense_parent[id] : sparse.at(id).second; };
  using Item = std::pair<float, long long>;  // f, id
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  auto heuristic = [&](int lattice) {
    const Eigen::Vector2d w = area_.PixelToWorld((lattice / cols_) * s, (lattice % cols_) * s);
    return static_cast<float>((w - goal_pos).norm());
  };
  // The robot first turns in place where it stands (not at the lattice point): sweep both ways
  // from its heading in 3-degree steps while the annotator keeps the plan there, and start from
  // every heading the sweep reaches, remembering which way it turned.
  int start_turn[16] = {};
  auto start_ok = [&](double yaw) {
    if (step(0, annotator_.Annotate({start.x, start.y, yaw})) < 0) return false;
    if (!margin) return true;
    return step(0, annotator_.Annotate({start.x, start.y, yaw - options_.heading_margin})) >= 0 &&
           step(0, annotator_.Annotate({start.x, start.y, yaw + options_.heading_margin})) >= 0;
  };
  const double step_angle = 3.0 * M_PI / 180.0;
  for (int dir : {1, -1}) {
    for (int i = 0; i * step_angle <= 2 * M_PI; ++i) {
      const double yaw = start.yaw + dir * i * step_angle;
      if (i > 0 && !start_ok(yaw)) break;
      const int k = NearestHeading(yaw);
      if (std::abs(WrapAngle(yaw - HeadingOf(k))) > step_angle / 2 + 1e-9 && i > 0) continue;
      const long long id = key(start_lattice * 16 + k, 0);
      const float c = static_cast<float>(options_.turn_cost * (i * step_angle) / (M_PI / 8));
      if (c < cost_of(id)) {
        set_cost(id, c, -1);
        start_turn[k] = dir * std::max(1, static_cast<int>(std::lround(i * step_angle / (M_PI / 8))));
        open.push({c + heuristic(start_lattice), id});
      }
    }
  }
  {  // the nearest heading is always a start (the robot is not judged at its start pose)
    const long long id = key(start_lattice * 16 + NearestHeading(start.yaw), 0);
    if (!std::isfinite(cost_of(id))) {
      set_cost(id, 0, -1);
      open.push({heuristic(start_lattice), id});
    }
  }
  const double step_m = s * area_.resolution();
  long long found = -1;
  while (!open.empty()) {
    const auto [f, id] = open.top();
    open.pop();
    const int state = static_cast<int>(id / P), p = static_cast<int>(id % P);
    const int lattice = state / 16, k = state % 16;
    const float g = cost_of(id);
    if (f - heuristic(lattice) > g + 1e-4f) continue;  // stale
    if (++result.expansions > options_.max_expansions) break;
    const int here = Annotation(lattice, k);
    if (here == goal && (!neighbour || adjacent(plan.nodes[p], goal))) {
      found = id;
      break;
    }
    const int a = lattice / cols_, b = lattice % cols_;
    auto relax = [&](int next_state, int q, float c) {
      const long long nid = key(next_state, q);
      if (c < cost_of(nid)) {
        set_cost(nid, c, id);
        open.push({c + heuristic(next_state / 16), nid});
      }
    };
    // Turn in place by one heading step (not at the start point: the robot turns where it stands,
    // which the start sweep above covers).
    if (lattice != start_lattice) {
      for (int dk : {1, 15}) {
        const int k2 = (k + dk) % 16;
        const int q = enter(p, lattice, k2);
        if (q >= 0) relax(lattice * 16 + k2, q, g + static_cast<float>(options_.turn_cost));
      }
    }
    // Move forward.
    const int na = a + kMoves[k][0], nb = b + kMoves[k][1];
    if (na < 0 || nb < 0 || na >= rows_ || nb >= cols_) continue;
    const int next_lattice = na * cols_ + nb;
    if (!free_[next_lattice]) continue;
    // Knight moves pass between lattice points: the two points they pass must be free too.
    if (std::abs(kMoves[k][0]) + std::abs(kMoves[k][1]) == 3) {
      const int ha = a + kMoves[k][0] / 2, hb = b + kMoves[k][1] / 2;
      const int ia = a + (kMoves[k][0] - kMoves[k][0] / 2), ib = b + (kMoves[k][1] - kMoves[k][1] / 2);
      if (!free_[static_cast<size_t>(ha) * cols_ + hb] || !free_[static_cast<size_t>(ia) * cols_ + ib]) continue;
    } else if (kMoves[k][0] != 0 && kMoves[k][1] != 0) {
      if (!free_[static_cast<size_t>(a) * cols_ + nb] || !free_[static_cast<size_t>(na) * cols_ + b]) continue;
    }
    // The nodes the robot meets on the way (samples along the move), then the new state.
    const MoveNodes& mv = Move(lattice, k);
    if (!set_ok(p, margin ? mv.robust : mv.plain)) continue;
    const int q = enter(p, next_lattice, k);
    if (q < 0) continue;
    const double len = step_m * std::hypot(kMoves[k][0], kMoves[k][1]);
    const double clear = std::min(clearance_[lattice], clearance_[next_lattice]);
    const double penalty = clear < 0.45 ? options_.wall_cost * (0.45 - clear) / 0.25 : 0.0;
    relax(next_lattice * 16 + k, q, g + static_cast<float>(len * (1.0 + penalty)));
  }
  if (found < 0) return result;
  std::vector<int> states;
  for (long long id = found; id >= 0; id = parent_of(id)) states.push_back(static_cast<int>(id / P));
  std::reverse(states.begin(), states.end());
  // The first goal state lies on the border where the goal wins; go on a little (up to 0.3 m)
  // while the goal holds, so that the robot stops well inside it.
  for (int extra = 0; extra < 3; ++extra) {
    const int st = states.back(), lattice = st / 16, k = st % 16;
    const int na = lattice / cols_ + kMoves[k][0], nb = lattice % cols_ + kMoves[k][1];
    if (na < 0 || nb < 0 || na >= rows_ || nb >= cols_) break;
    const int next = na * cols_ + nb;
    if (!free_[next] || Annotation(next, k) != goal) break;
    states.push_back(next * 16 + k);
  }
  result.found = true;
  int prev_k = -1;
  for (int st : states) {
    const int lattice = st / 16;
    const Eigen::Vector2d w = area_.PixelToWorld((lattice / cols_) * s, (lattice % cols_) * s);
    if (!result.points.empty() && (result.points.back() - w).norm() < 1e-9) {
      result.headings.back() = HeadingOf(st % 16);  // a turn in place
      result.turns.back() += ((st % 16) - prev_k + 16) % 16 == 1 ? 1 : -1;
      prev_k = st % 16;
      continue;
    }
    result.points.push_back(w);
    result.headings.push_back(HeadingOf(st % 16));
    result.turns.push_back(result.points.size() == 1 ? start_turn[st % 16] : 0);
    prev_k = st % 16;
  }
  return result;
}

namespace {

struct SmoothnessResidual {
  template <typename T>
  bool operator()(const T* a, const T* b, const T* c, T* r) const {
    r[0] = T(weight) * (a[0] - T(2) * b[0] + c[0]);
    r[1] = T(weight) * (a[1] - T(2) * b[1] + c[1]);
    return true;
  }
  double weight;
};

struct AnchorResidual {
  template <typename T>
  bool operator()(const T* p, T* r) const {
    r[0] = T(weight) * (p[0] - T(x));
    r[1] = T(weight) * (p[1] - T(y));
    return true;
  }
  double x, y, weight;
};

struct ClearanceResidual {
  template <typename T>
  bool operator()(const T* p, T* r) const {
    // Grid coordinates of the clearance map: row down, col right.
    const T col = (p[0] - T(origin_x)) / T(res);
    const T row = T(rows - 1) - (p[1] - T(origin_y)) / T(res);
    T c;
    interp->Evaluate(row, col, &c);
    r[0] = c < T(safe) ? T(weight) * (T(safe) - c) : T(0);
    return true;
  }
  const ceres::BiCubicInterpolator<ceres::Grid2D<float, 1>>* interp;
  double origin_x, origin_y, res;
  int rows;
  double safe, weight;
};

}  // namespace

std::vector<Eigen::Vector2d> SmoothPath(const Area& area, const std::vector<Eigen::Vector2d>& points,
                                        double anchor_weight) {
  if (points.size() < 3) return points;
  // Resample densely (every 0.1 m) so the band can bend.
  std::vector<Eigen::Vector2d> band{points[0]};
  for (size_t i = 1; i < points.size(); ++i) {
    const Eigen::Vector2d d = points[i] - points[i - 1];
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / 0.1)));
    for (int k = 1; k <= n; ++k) band.push_back(points[i - 1] + d * (static_cast<double>(k) / n));
  }
  const ceres::Grid2D<float, 1> grid(area.clearance.data.data(), 0, area.rows, 0, area.cols);
  const ceres::BiCubicInterpolator<ceres::Grid2D<float, 1>> interp(grid);
  std::vector<Eigen::Vector2d> orig = band;
  ceres::Problem problem;
  for (size_t i = 0; i < band.size(); ++i) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<AnchorResidual, 2, 2>(
                                 new AnchorResidual{orig[i].x(), orig[i].y(), anchor_weight}),
                             nullptr, band[i].data());
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ClearanceResidual, 1, 2>(new ClearanceResidual{
                                 &interp, area.meta.origin_x, area.meta.origin_y, area.resolution(), area.rows, 0.45, 4.0}),
                             nullptr, band[i].data());
    if (i > 0 && i + 1 < band.size()) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<SmoothnessResidual, 2, 2, 2, 2>(new SmoothnessResidual{3.0}),
                               nullptr, band[i - 1].data(), band[i].data(), band[i + 1].data());
    }
  }
  problem.SetParameterBlockConstant(band.front().data());
  problem.SetParameterBlockConstant(band.back().data());
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = 30;
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return band;
}

ExpertAgent::ExpertAgent(const PathSearchOptions& options, bool smooth, bool pursuit)
    : options_(options), smooth_(smooth), try_pursuit_(pursuit) {}

void ExpertAgent::Reset(const EpisodeContext& ctx) {
  if (!ctx.annotator) throw std::logic_error("expert: needs the annotator");
  if (area_ != ctx.area || !search_) {
    area_ = ctx.area;
    search_ = std::make_unique<PlanConsistentSearch>(*ctx.area, *ctx.annotator, options_);
  }
  search_->set_neighbour_rule(ctx.neighbour_protocol);
  neighbour_ = ctx.neighbour_protocol;
  const PathSearchResult r = search_->Find(*ctx.plan, ctx.start_pose);
  found_ = r.found;
  smoothed_ = false;
  path_.clear();
  target_ = 0;
  if (!r.found) return;
  path_ = r.points;
  final_heading_ = r.headings.back();
  std::vector<int> plan_index(ctx.area->topo.nodes.size(), -1);
  for (size_t i = 0; i < ctx.plan->nodes.size(); ++i) plan_index[ctx.plan->nodes[i]] = static_cast<int>(i);
  auto use = [&](const std::vector<Eigen::Vector2d>& points, bool raw) {
    path_ = points;
    turns_.assign(path_.size(), 0);
    turns_[0] = r.turns[0];  // the first turn, from the start heading
    if (raw) turns_ = r.turns;
    target_ = 1;
  };
  // Prefer the Ceres-smoothed band tracked by pursuit, whose commands change continuously with
  // the state (what the behaviour networks learn from), then the band by segment tracking, when
  // a dry run of the controller along it keeps the plan; else the lattice path as it is.
  pursuit_ = false;
  if (smooth_) {
    for (bool pursuit : {true, false}) {
      if (pursuit && !try_pursuit_) continue;
      for (double anchor : {0.3, 1.0}) {
        use(SmoothPath(*ctx.area, r.points, anchor), false);
        pursuit_ = pursuit;
        if (DryRun(ctx, plan_index)) {
          smoothed_ = true;
          break;
        }
      }
      if (smoothed_) break;
    }
    if (!smoothed_) pursuit_ = false;
  }
  if (!smoothed_) use(r.points, true);
}

bool ExpertAgent::DryRun(const EpisodeContext& ctx, const std::vector<int>& plan_index) {
  const size_t saved_target = target_;
  Pose2 p = ctx.start_pose;
  const int goal = ctx.plan->nodes.back();
  const double dt = 0.02;
  bool ok = false;
  int labelled = ctx.start_node;
  for (int step = 0; step < 4000; ++step) {
    const Action a = Track(p);
    const double v = std::clamp(a.v, -RobotSpec::kMaxLinear, RobotSpec::kMaxLinear);
    const double w = std::clamp(a.w, -RobotSpec::kMaxAngular, RobotSpec::kMaxAngular);
    for (int i = 0; i < 10; ++i) {
      p.x += dt * v * std::cos(p.yaw);
      p.y += dt * v * std::sin(p.yaw);
      p.yaw += dt * w;
    }
    if (ctx.area->ClearanceAt({p.x, p.y}) < RobotSpec::kRadius + 0.03) break;
    int n = neighbour_ ? ctx.annotator->AnnotateWithNeighbourRule(p, labelled) : ctx.annotator->Annotate(p);
    if (n == NodeAnnotator::kUnlabelled) n = NodeAnnotator::kNone;
    if (n >= 0) labelled = n;
    if (n >= 0 && plan_index[n] < 0) break;
    if (n == goal) {
      ok = true;
      break;
    }
    if (a.v == 0 && a.w == 0) break;  // finished without reaching the goal
  }
  target_ = saved_target;
  return ok;
}


Action ExpertAgent::Act(const Observation& obs) {
  if (path_.size() < 2 || !obs.pose) return {};  // no plan-consistent path: stay put (the episode fails)
  return Track(*obs.pose);
}

bool ExpertAgent::NextSegment(const Eigen::Vector2d& pos, bool behind_is_start) {
  for (; target_ < path_.size(); ++target_) {
    const Eigen::Vector2d s0 = path_[target_ - 1], s1 = path_[target_];
    const double len = (s1 - s0).norm();
    if (len < 1e-9) continue;
    const double along = (pos - s0).dot((s1 - s0) / len);
    if (len - (behind_is_start ? std::max(0.0, along) : along) >= 0.01) return true;
  }
  return false;
}

Action ExpertAgent::Pursue(const Pose2& p) {
  Action a;
  const Eigen::Vector2d pos(p.x, p.y);
  const double T = RobotSpec::kControlPeriod;
  const double kLookahead = 0.35, kStop = 45.0 * M_PI / 180.0;
  auto clamp_w = [&](double w) { return std::clamp(w, -RobotSpec::kMaxAngular, RobotSpec::kMaxAngular); };
  if (!NextSegment(pos, true)) {  // at the end: face the final heading
    a.w = clamp_w(WrapAngle(final_heading_ - p.yaw) / T);
    return a;
  }
  const double along = std::max(0.0, (pos - path_[target_ - 1]).dot((path_[target_] - path_[target_ - 1]).normalized()));
  // The point kLookahead along the path from the robot's projection on the current segment, and
  // the path length left to the end.
  Eigen::Vector2d look = path_.back();
  double left = 0;
  {
    const Eigen::Vector2d s0 = path_[target_ - 1], s1 = path_[target_];
    const Eigen::Vector2d u = (s1 - s0).normalized();
    Eigen::Vector2d from = s0 + u * along;
    double need = kLookahead;
    bool found = false;
    for (size_t i = target_; i < path_.size(); ++i) {
      const double d = (path_[i] - from).norm();
      if (!found && d >= need) {
        look = from + (path_[i] - from) * (need / d);
        found = true;
      }
      if (!found) need -= d;
      left += d;
      from = path_[i];
    }
  }
  const Eigen::Vector2d to = look - pos;
  double err = to.norm() < 1e-6 ? WrapAngle(final_heading_ - p.yaw) : WrapAngle(std::atan2(to.y(), to.x()) - p.yaw);
  if (std::abs(err) > kStop) {
    // Turn in place, the way the search turned at this point when that is the long way round.
    const int hint = turns_[target_ - 1];
    if (hint != 0 && (err > 0) != (hint > 0) && std::abs(err) > M_PI / 2) err += hint > 0 ? 2 * M_PI : -2 * M_PI;
    a.w = clamp_w(err / T);
    return a;
  }
  a.v = std::min({RobotSpec::kMaxLinear * (1.0 - std::abs(err) / kStop), left / T});
  a.w = clamp_w(2.5 * err);
  return a;
}

Action ExpertAgent::Track(const Pose2& p) {
  if (pursuit_) return Pursue(p);
  Action a;
  const Eigen::Vector2d pos(p.x, p.y);
  const double T = RobotSpec::kControlPeriod;
  const double kTurnInPlace = 12.0 * M_PI / 180.0;
  auto clamp_w = [&](double w) { return std::clamp(w, -RobotSpec::kMaxAngular, RobotSpec::kMaxAngular); };
  // Segment following: path_[target_ - 1] -> path_[target_].
  if (!NextSegment(pos, false)) {  // at the end: face the final heading
    a.w = clamp_w(WrapAngle(final_heading_ - p.yaw) / T);
    return a;
  }
  const Eigen::Vector2d s0 = path_[target_ - 1], s1 = path_[target_];
  const Eigen::Vector2d u = (s1 - s0).normalized();
  const double remaining = (s1 - s0).norm() - (pos - s0).dot(u);
  const double cross = u.x() * (pos - s0).y() - u.y() * (pos - s0).x();  // > 0: left of the segment
  const double seg_heading = std::atan2(u.y(), u.x());
  // Steer back onto the segment, by at most 8 degrees.
  const double desired = seg_heading - std::clamp(std::atan2(cross, 0.25), -0.14, 0.14);
  double err = WrapAngle(desired - p.yaw);
  if (std::abs(err) > kTurnInPlace) {
    // Turn the way the search turned at this point (it may have gone the long way round to keep
    // the plan).
    const int hint = turns_[target_ - 1];
    if (hint != 0 && (err > 0) != (hint > 0) && std::abs(err) > M_PI / 2) err += hint > 0 ? 2 * M_PI : -2 * M_PI;
    a.w = clamp_w(err / T);
    return a;
  }
  // Drive no further this period than the end of the straight run ahead (segments within the
  // in-place turning threshold of this one), so that turns happen where the path turns.
  double reach = remaining;
  for (size_t i = target_ + 1; i < path_.size() && reach < RobotSpec::kMaxLinear * T; ++i) {
    const Eigen::Vector2d d = path_[i] - path_[i - 1];
    if (d.norm() < 1e-9) continue;
    if (std::abs(WrapAngle(std::atan2(d.y(), d.x()) - seg_heading)) > kTurnInPlace) break;
    reach += d.norm();
  }
  a.v = std::min(RobotSpec::kMaxLinear, reach / T);
  a.w = clamp_w(err / T);
  return a;
}

}  // namespace gnbench
