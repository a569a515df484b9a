#include "server/expert/lattice_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <queue>
#include <tuple>
#include <unordered_map>

#include "server/area/tasks.h"
#include "server/common/angles.h"

namespace gnbench {
namespace {

constexpr int kH = PlanConsistentSearch::kHeadings;

// 16 lattice moves (row, col), counter-clockwise from +x (col up is -row).
constexpr int kMoves[kH][2] = {{0, 1},   {-1, 2},  {-1, 1}, {-2, 1}, {-1, 0}, {-2, -1},
                               {-1, -1}, {-1, -2}, {0, -1}, {1, -2}, {1, -1}, {2, -1},
                               {1, 0},   {2, 1},   {1, 1},  {1, 2}};
// The headings' spacing, the unit of turn_cost.
constexpr double kHeadingStep = kPi / 8;
// Sample points along a forward move, as fractions of it.
constexpr double kMoveSamples[] = {0.25, 0.5, 0.75};

int NearestHeading(double yaw) {
  int best = 0;
  double best_d = 1e9;
  for (int k = 0; k < kH; ++k) {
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
  annotation_.assign(free_.size() * kH, kNotComputed);
  margin_lo_.assign(free_.size() * kH, kNotComputed);
  margin_hi_.assign(free_.size() * kH, kNotComputed);
  moves_.assign(free_.size() * kH, MoveNodes{});
}

Eigen::Vector2d PlanConsistentSearch::LatticeWorld(int lattice) const {
  const int s = options_.lattice_step;
  return area_.PixelToWorld((lattice / cols_) * s, (lattice % cols_) * s);
}

std::pair<int, int> PlanConsistentSearch::MarginAnnotations(int lattice, int k) {
  const size_t i = static_cast<size_t>(lattice) * kH + k;
  if (margin_lo_[i] == kNotComputed) {
    const Eigen::Vector2d w = LatticeWorld(lattice);
    margin_lo_[i] = static_cast<int16_t>(
        annotator_.Annotate({w.x(), w.y(), HeadingOf(k) - options_.heading_margin}));
    margin_hi_[i] = static_cast<int16_t>(
        annotator_.Annotate({w.x(), w.y(), HeadingOf(k) + options_.heading_margin}));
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
  int16_t& a = annotation_[static_cast<size_t>(lattice) * kH + k];
  if (a == kNotComputed) {
    const Eigen::Vector2d w = LatticeWorld(lattice);
    a = static_cast<int16_t>(annotator_.Annotate({w.x(), w.y(), HeadingOf(k)}));
  }
  return a;
}

const PlanConsistentSearch::MoveNodes& PlanConsistentSearch::Move(int lattice, int k) {
  MoveNodes& mv = moves_[static_cast<size_t>(lattice) * kH + k];
  if (mv.computed) return mv;
  mv.computed = true;
  const int s = options_.lattice_step;
  const int a = lattice / cols_, b = lattice % cols_;
  const double h = HeadingOf(k);
  const Eigen::Vector2d normal(-std::sin(h), std::cos(h));
  auto add = [](std::array<int16_t, 4>& set, int n) {
    for (int16_t& x : set) {
      if (x == n) return;
      if (x == kNotComputed) {
        x = static_cast<int16_t>(n);
        return;
      }
    }
    set[3] = kMixed;
  };
  for (double t : kMoveSamples) {
    const Eigen::Vector2d w =
        area_.PixelToWorld((a + t * kMoves[k][0]) * s, (b + t * kMoves[k][1]) * s);
    const int n = annotator_.Annotate({w.x(), w.y(), h});
    add(mv.plain, n);
    add(mv.robust, n);
    for (double dh : {-options_.heading_margin, options_.heading_margin}) {
      add(mv.robust, annotator_.Annotate({w.x(), w.y(), h + dh}));
    }
    for (double off : {-options_.lateral_margin, options_.lateral_margin}) {
      const Eigen::Vector2d q = w + off * normal;
      add(mv.robust, annotator_.Annotate({q.x(), q.y(), h}));
    }
  }
  return mv;
}

int PlanConsistentSearch::StartLattice(const Pose2& start) const {
  const int s = options_.lattice_step;
  const Pixel sp = area_.WorldToPixel({start.x, start.y});
  int start_lattice = -1;
  double best = 1e9;
  for (int da = -3; da <= 3; ++da) {
    for (int db = -3; db <= 3; ++db) {
      const int a = sp.row / s + da, b = sp.col / s + db;
      if (a < 0 || b < 0 || a >= rows_ || b >= cols_ || !Free(a, b)) continue;
      const Eigen::Vector2d w = area_.PixelToWorld(a * s, b * s);
      const double d = (w - Eigen::Vector2d(start.x, start.y)).norm();
      if (d < best) {
        best = d;
        start_lattice = a * cols_ + b;
      }
    }
  }
  return start_lattice;
}

bool PlanConsistentSearch::MoveIsFree(int a, int b, int k) const {
  const int na = a + kMoves[k][0], nb = b + kMoves[k][1];
  if (na < 0 || nb < 0 || na >= rows_ || nb >= cols_) return false;
  if (!Free(na, nb)) return false;
  // Knight moves pass between lattice points: the two points they pass must be free too.
  if (std::abs(kMoves[k][0]) + std::abs(kMoves[k][1]) == 3) {
    const int ha = a + kMoves[k][0] / 2, hb = b + kMoves[k][1] / 2;
    const int ia = a + (kMoves[k][0] - kMoves[k][0] / 2);
    const int ib = b + (kMoves[k][1] - kMoves[k][1] / 2);
    return Free(ha, hb) && Free(ia, ib);
  }
  if (kMoves[k][0] != 0 && kMoves[k][1] != 0) return Free(a, nb) && Free(na, b);
  return true;
}

// One search: the protocol as a transition on the last labelled plan index p (the authors'
// protocol has one label state and leaves p at 0), and the open list with its costs (dense over
// the states for the authors' protocol, hashed over (state, p) for the neighbour rule).
struct PlanConsistentSearch::Search {
  Search(PlanConsistentSearch& o, const Plan& plan, bool margin)
      : owner(o), plan(plan), margin(margin), topo(o.area_.topo) {
    plan_index.assign(topo.nodes.size(), -1);
    for (size_t i = 0; i < plan.nodes.size(); ++i) plan_index[plan.nodes[i]] = static_cast<int>(i);
    goal = plan.nodes.back();
    goal_pos = topo.nodes[goal].world;
    neighbour = o.options_.neighbour_rule;
    diagnose = o.options_.diagnose;
    if (diagnose) reached.assign(plan.nodes.size(), 0);
    P = neighbour ? static_cast<int>(plan.nodes.size()) : 1;
    dense = P == 1;
    if (dense && o.dense_cost_.size() != o.free_.size() * kH) {
      o.dense_cost_.assign(o.free_.size() * kH, std::numeric_limits<float>::infinity());
      o.dense_parent_.assign(o.free_.size() * kH, -1);
      o.touched_.clear();
    }
    for (long long id : o.touched_) {
      o.dense_cost_[id] = std::numeric_limits<float>::infinity();
      o.dense_parent_[id] = -1;
    }
    o.touched_.clear();
  }

  bool Adjacent(int a, int b) const {
    return a == b || topo.FindEdge(a, b) >= 0 || topo.FindEdge(b, a) >= 0;
  }
  // The new p after annotation n, or -1 when n ends the episode as a deviation.
  int Step(int p, int n) const {
    if (n < 0) return p;
    if (!neighbour) return plan_index[n] >= 0 ? 0 : -1;
    if (!Adjacent(plan.nodes[p], n)) return p;  // unlabelled under the neighbour rule
    return plan_index[n] >= 0 ? plan_index[n] : -1;
  }
  bool SetOk(int p, const std::array<int16_t, 4>& set) {
    for (int16_t n : set) {
      if (n == kMixed) return false;
      if (n != kNotComputed && Step(p, n) < 0) return Blocked(n);
    }
    return true;
  }
  // A state's annotation, with the margin when asked: the new p, or -1.
  int Enter(int p, int lattice, int k) {
    const int n = owner.Annotation(lattice, k);
    const int q = Step(p, n);
    if (q < 0) {
      Blocked(n);
      return q;
    }
    if (!margin) return q;
    const auto [lo, hi] = owner.MarginAnnotations(lattice, k);
    for (int m : {lo, hi}) {
      if (Step(p, m) < 0) {
        Blocked(m);
        return -1;
      }
    }
    return q;
  }
  // Counts node n as a blocker of the state being expanded when diagnosing; false.
  bool Blocked(int n) {
    if (diagnose) blocked.push_back({n, expanding});
    return false;
  }
  // Whether the annotator keeps the plan for the robot at the start position facing `yaw`.
  bool StartOk(const Pose2& start, double yaw) const {
    const NodeAnnotator& an = owner.annotator_;
    if (Step(0, an.Annotate({start.x, start.y, yaw})) < 0) return false;
    if (!margin) return true;
    const double m = owner.options_.heading_margin;
    return Step(0, an.Annotate({start.x, start.y, yaw - m})) >= 0 &&
           Step(0, an.Annotate({start.x, start.y, yaw + m})) >= 0;
  }

  long long Key(int state, int p) const { return static_cast<long long>(state) * P + p; }
  float CostOf(long long id) const {
    if (dense) return owner.dense_cost_[id];
    auto it = sparse.find(id);
    return it == sparse.end() ? std::numeric_limits<float>::infinity() : it->second.first;
  }
  void SetCost(long long id, float c, long long parent) {
    if (dense) {
      if (!std::isfinite(owner.dense_cost_[id])) owner.touched_.push_back(id);
      owner.dense_cost_[id] = c;
      owner.dense_parent_[id] = parent;
    } else {
      sparse[id] = {c, parent};
    }
  }
  long long ParentOf(long long id) const {
    return dense ? owner.dense_parent_[id] : sparse.at(id).second;
  }
  float Heuristic(int lattice) const {
    return static_cast<float>((owner.LatticeWorld(lattice) - goal_pos).norm());
  }
  void Relax(long long from, int next_state, int q, float c) {
    const long long nid = Key(next_state, q);
    if (c < CostOf(nid)) {
      SetCost(nid, c, from);
      open.push({c + Heuristic(next_state / kH), nid});
    }
  }

  PlanConsistentSearch& owner;
  const Plan& plan;
  const bool margin;
  const TopoMap& topo;
  std::vector<int> plan_index;
  int goal = -1;
  Eigen::Vector2d goal_pos;
  bool neighbour = false;
  bool diagnose = false;
  std::vector<std::pair<int, int>> blocked;  // (off-plan node, lattice point it stopped)
  int expanding = -1;                        // the lattice point being expanded
  std::vector<uint8_t> reached;  // per plan index: annotated at an expanded state (diagnose)
  int P = 1;                     // label states
  bool dense = true;
  std::unordered_map<long long, std::pair<float, long long>> sparse;
  using Item = std::pair<float, long long>;  // f, id
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
};

// The robot first turns in place where it stands (not at the lattice point): sweep both ways from
// its heading while the annotator keeps the plan there, and start from every heading the sweep
// reaches, remembering which way it turned (start_turn, by heading).
void PlanConsistentSearch::SeedStarts(Search& sr, const Pose2& start, int start_lattice,
                                      int* start_turn) {
  const double step_angle = options_.start_sweep_step;
  for (int dir : {1, -1}) {
    for (int i = 0; i * step_angle <= 2 * kPi; ++i) {
      const double yaw = start.yaw + dir * i * step_angle;
      if (i > 0 && !sr.StartOk(start, yaw)) break;
      const int k = NearestHeading(yaw);
      if (std::abs(WrapAngle(yaw - HeadingOf(k))) > step_angle / 2 + 1e-9 && i > 0) continue;
      const long long id = sr.Key(start_lattice * kH + k, 0);
      const float c = static_cast<float>(options_.turn_cost * (i * step_angle) / kHeadingStep);
      if (c < sr.CostOf(id)) {
        sr.SetCost(id, c, -1);
        start_turn[k] =
            dir * std::max(1, static_cast<int>(std::lround(i * step_angle / kHeadingStep)));
        sr.open.push({c + sr.Heuristic(start_lattice), id});
      }
    }
  }
  {  // the nearest heading is always a start (the robot is not judged at its start pose)
    const long long id = sr.Key(start_lattice * kH + NearestHeading(start.yaw), 0);
    if (!std::isfinite(sr.CostOf(id))) {
      sr.SetCost(id, 0, -1);
      sr.open.push({sr.Heuristic(start_lattice), id});
    }
  }
}

// The successors of state `id` (cost g): a turn in place, a move forward.
void PlanConsistentSearch::Expand(Search& sr, long long id, float g, int start_lattice,
                                  bool margin) {
  const int state = static_cast<int>(id / sr.P), p = static_cast<int>(id % sr.P);
  const int lattice = state / kH, k = state % kH;
  // Turn in place by one heading step (not at the start point: the robot turns where it stands,
  // which the start sweep covers).
  if (lattice != start_lattice) {
    for (int dk : {1, kH - 1}) {
      const int k2 = (k + dk) % kH;
      const int q = sr.Enter(p, lattice, k2);
      if (q >= 0) sr.Relax(id, lattice * kH + k2, q, g + static_cast<float>(options_.turn_cost));
    }
  }
  // Move forward: the nodes the robot meets on the way (samples along the move), then the new
  // state.
  const int a = lattice / cols_, b = lattice % cols_;
  if (!MoveIsFree(a, b, k)) return;
  const int next_lattice = (a + kMoves[k][0]) * cols_ + (b + kMoves[k][1]);
  const MoveNodes& mv = Move(lattice, k);
  if (!sr.SetOk(p, margin ? mv.robust : mv.plain)) return;
  const int q = sr.Enter(p, next_lattice, k);
  if (q < 0) return;
  const double step_m = options_.lattice_step * area_.resolution();
  const double len = step_m * std::hypot(kMoves[k][0], kMoves[k][1]);
  const double clear = std::min(clearance_[lattice], clearance_[next_lattice]);
  const double penalty =
      clear < options_.near_wall
          ? options_.wall_cost * (options_.near_wall - clear) / options_.near_wall_span
          : 0.0;
  sr.Relax(id, next_lattice * kH + k, q, g + static_cast<float>(len * (1.0 + penalty)));
}

PathSearchResult PlanConsistentSearch::FindWithMargin(const Plan& plan, const Pose2& start,
                                                      bool margin) {
  PathSearchResult result;
  const int start_lattice = StartLattice(start);
  if (start_lattice < 0) return result;
  Search sr(*this, plan, margin);
  int start_turn[kH] = {};
  SeedStarts(sr, start, start_lattice, start_turn);
  long long found = -1;
  while (!sr.open.empty()) {
    const auto [f, id] = sr.open.top();
    sr.open.pop();
    const int state = static_cast<int>(id / sr.P), p = static_cast<int>(id % sr.P);
    const int lattice = state / kH, k = state % kH;
    const float g = sr.CostOf(id);
    if (f - sr.Heuristic(lattice) > g + 1e-4f) continue;  // stale
    if (++result.expansions > options_.max_expansions) break;
    const int here = Annotation(lattice, k);
    if (sr.diagnose) {
      sr.expanding = lattice;
      if (here >= 0 && sr.plan_index[here] >= 0) sr.reached[sr.plan_index[here]] = 1;
    }
    if (here == sr.goal && (!sr.neighbour || sr.Adjacent(plan.nodes[p], sr.goal))) {
      found = id;
      break;
    }
    Expand(sr, id, g, start_lattice, margin);
  }
  if (found < 0) {
    if (sr.diagnose) Diagnose(sr, result);
    return result;
  }
  std::vector<int> states;
  for (long long id = found; id >= 0; id = sr.ParentOf(id)) {
    states.push_back(static_cast<int>(id / sr.P));
  }
  std::reverse(states.begin(), states.end());
  PathSearchResult path = ToPath(ExtendIntoGoal(std::move(states), sr.goal), start_turn);
  path.expansions = result.expansions;
  return path;
}

// The blockers that count are those met near the gap: within kGapReach of the first plan node
// after the last one reached (the goal when that is the one before it) or of the last reached.
// Most frequent first; a blocker standing where a plan node stands (a corridor node's twin) comes
// after the others, as no edit could move it out of the way without the plan node.
void PlanConsistentSearch::Diagnose(const Search& sr, PathSearchResult& result) {
  constexpr double kGapReach = 2.5;   // m
  constexpr double kSamePlace = 0.3;  // m
  int last = 0;
  for (size_t i = 0; i < sr.reached.size(); ++i) {
    if (!sr.reached[i]) continue;
    result.reached.push_back(sr.plan.nodes[i]);
    last = static_cast<int>(i);
  }
  const int gap = sr.plan.nodes[std::min<size_t>(last + 1, sr.plan.nodes.size() - 1)];
  const Eigen::Vector2d gap_pos = sr.topo.nodes[gap].world;
  const Eigen::Vector2d last_pos = sr.topo.nodes[sr.plan.nodes[last]].world;
  std::map<int, int> count;
  for (const auto& [n, lattice] : sr.blocked) {
    const Eigen::Vector2d w = LatticeWorld(lattice);
    if ((w - gap_pos).norm() <= kGapReach || (w - last_pos).norm() <= kGapReach) ++count[n];
  }
  auto on_plan_spot = [&](int n) {
    for (int m : sr.plan.nodes) {
      if ((sr.topo.nodes[m].world - sr.topo.nodes[n].world).norm() < kSamePlace) return true;
    }
    return false;
  };
  std::vector<std::tuple<bool, int, int>> order;  // on a plan node's spot, -count, node
  for (const auto& [n, c] : count) order.emplace_back(on_plan_spot(n), -c, n);
  std::sort(order.begin(), order.end());
  for (const auto& [spot, c, n] : order) result.blockers.push_back({n, -c});
}

std::vector<int> PlanConsistentSearch::ExtendIntoGoal(std::vector<int> states, int goal) {
  for (int extra = 0; extra < options_.goal_overshoot_moves; ++extra) {
    const int st = states.back(), lattice = st / kH, k = st % kH;
    const int na = lattice / cols_ + kMoves[k][0], nb = lattice % cols_ + kMoves[k][1];
    if (na < 0 || nb < 0 || na >= rows_ || nb >= cols_) break;
    const int next = na * cols_ + nb;
    if (!free_[next] || Annotation(next, k) != goal) break;
    states.push_back(next * kH + k);
  }
  return states;
}

PathSearchResult PlanConsistentSearch::ToPath(const std::vector<int>& states,
                                              const int start_turn[]) {
  PathSearchResult result;
  result.found = true;
  int prev_k = -1;
  for (int st : states) {
    const Eigen::Vector2d w = LatticeWorld(st / kH);
    if (!result.points.empty() && (result.points.back() - w).norm() < 1e-9) {
      result.headings.back() = HeadingOf(st % kH);  // a turn in place
      result.turns.back() += ((st % kH) - prev_k + kH) % kH == 1 ? 1 : -1;
      prev_k = st % kH;
      continue;
    }
    result.points.push_back(w);
    result.headings.push_back(HeadingOf(st % kH));
    result.turns.push_back(result.points.size() == 1 ? start_turn[st % kH] : 0);
    prev_k = st % kH;
  }
  return result;
}

}  // namespace gnbench
