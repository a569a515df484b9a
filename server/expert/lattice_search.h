#pragma once
// The expert's plan-consistent lattice search: a path from the start pose to the goal node along
// which the annotator keeps the robot on the plan at every state. Whether such a path exists
// decides a task's protocol ceiling.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "server/area/area.h"
#include "server/area/planner.h"
#include "server/common/angles.h"
#include "server/eval/annotator.h"

namespace gnbench {

struct PathSearchOptions {
  double clearance = 0.2;   // m from a lattice point's cell centre to the nearest non-free cell
  int lattice_step = 2;     // map cells between lattice points (0.1 m on 0.05 m maps)
  double turn_cost = 0.08;  // metres-equivalent per 22.5 degrees (one heading) turned in place
  // Driving close to obstacles costs more: per metre driven, wall_cost * (near_wall - c) /
  // near_wall_span extra where the clearance c of the move's ends is below near_wall.
  double wall_cost = 1.5;        // dimensionless
  double near_wall = 0.45;       // m
  double near_wall_span = 0.25;  // m
  int max_expansions = 4000000;  // states expanded before the search gives up
  // A state is entered only when the annotator keeps the plan also for headings this far to
  // either side, so that tracking errors do not flip the node; when no such path exists the search
  // is repeated without the margin (the protocol ceiling is decided by that plain search).
  // 14 degrees: together the margins of neighbouring headings (up to 26.6 degrees apart) cover
  // every heading an in-place turn passes.
  double heading_margin = Radians(14.0);
  // With the margin, a forward move's samples are also annotated this far to either side of it
  // (tracking errors across the path).
  double lateral_margin = 0.03;  // m
  // The robot first turns in place where it stands, sweeping in steps of this angle.
  double start_sweep_step = Radians(3.0);  // rad
  // The path goes on past the first goal state by up to this many moves while the goal holds
  // (the first goal state lies on the border where the goal wins).
  int goal_overshoot_moves = 3;
  // The dataset annotator's neighbour rule as the protocol (see EpisodeOptions::protocol).
  bool neighbour_rule = false;
  // Record why a search fails (PathSearchResult::reached and blockers); off in episodes.
  bool diagnose = false;
};

struct PathSearchResult {
  bool found = false;
  bool robust = false;                  // found with the heading margin
  std::vector<Eigen::Vector2d> points;  // lattice points, start ... goal
  std::vector<double> headings;         // heading at each point (the direction of travel into it)
  std::vector<int> turns;  // in-place turn at each point: steps of the 16 headings, signed
  int expansions = 0;
  // With PathSearchOptions::diagnose: the plan nodes annotated at the states the search expanded
  // (node indices, in plan order), and the nodes off the plan whose annotation stopped a move or a
  // turn within 2.5 m of the gap (the last plan node reached and the one after it), each with how
  // many times, the most frequent first, those standing on a plan node's spot last.
  std::vector<int> reached;
  std::vector<std::pair<int, int>> blockers;
};

// A* over (lattice point, 16 headings) states: a state moves forward along its heading (one of 16
// lattice moves) or turns in place by one heading; a state may be entered only where the
// annotator puts the robot on a plan node (or on no node); the search ends in a state annotated
// as the goal. Under the neighbour rule a state also carries the last labelled plan index.
// Annotations are cached per state, so one search object serves every episode of an area.
class PlanConsistentSearch {
 public:
  static constexpr int kHeadings = 16;
  PlanConsistentSearch(const Area& area, const NodeAnnotator& annotator,
                       const PathSearchOptions& options = {});
  // Tries with the heading margin first, then without.
  PathSearchResult Find(const Plan& plan, const Pose2& start);
  void set_neighbour_rule(bool on) { options_.neighbour_rule = on; }
  void set_diagnose(bool on) { options_.diagnose = on; }
  PathSearchResult FindWithMargin(const Plan& plan, const Pose2& start, bool margin);

  // The direction of lattice move k (radians, counter-clockwise from +x).
  static double HeadingOf(int k);

 private:
  // Sentinels of the annotation caches.
  static constexpr int16_t kNotComputed = -3;
  static constexpr int16_t kMixed = -4;  // a move meets more than four distinct nodes
  // The distinct annotator nodes met along a forward move, at its heading (plain) and also with
  // the heading and lateral margins (robust); kMixed when more than four differ.
  struct MoveNodes {
    std::array<int16_t, 4> plain{kNotComputed, kNotComputed, kNotComputed, kNotComputed};
    std::array<int16_t, 4> robust{kNotComputed, kNotComputed, kNotComputed, kNotComputed};
    bool computed = false;
  };
  struct Search;  // the state of one FindWithMargin call
  void SeedStarts(Search& sr, const Pose2& start, int start_lattice, int* start_turn);
  void Expand(Search& sr, long long id, float g, int start_lattice, bool margin);

  Eigen::Vector2d LatticeWorld(int lattice) const;
  bool Free(int a, int b) const { return free_[static_cast<size_t>(a) * cols_ + b] != 0; }
  int Annotation(int lattice, int k);  // cached annotator node of a state
  // Cached: the annotator's nodes at heading k - margin and k + margin.
  std::pair<int, int> MarginAnnotations(int lattice, int k);
  const MoveNodes& Move(int lattice, int k);
  // The free lattice point nearest the start position, -1 when none is within 3 points.
  int StartLattice(const Pose2& start) const;
  // Whether the forward move k from (a, b) to (na, nb) stays on free lattice points (diagonal and
  // knight moves also need the points they pass between).
  bool MoveIsFree(int a, int b, int k) const;
  // Fills a failed search's reached plan nodes and blockers.
  void Diagnose(const Search& sr, PathSearchResult& result);
  // The lattice states of a found path, extended past the first goal state.
  std::vector<int> ExtendIntoGoal(std::vector<int> states, int goal);
  // Points, headings and in-place turns of a found path.
  PathSearchResult ToPath(const std::vector<int>& states, const int start_turn[]);

  const Area& area_;
  const NodeAnnotator& annotator_;
  PathSearchOptions options_;
  int rows_ = 0, cols_ = 0;  // lattice size
  std::vector<uint8_t> free_;
  std::vector<float> clearance_;
  std::vector<int16_t> annotation_;  // per state
  std::vector<int16_t> margin_lo_, margin_hi_;
  std::vector<MoveNodes> moves_;
  // Costs and parents of the authors' protocol (one label state), dense over the states and kept
  // across searches; only the entries a search touched are reset at its start.
  std::vector<float> dense_cost_;
  std::vector<long long> dense_parent_;
  std::vector<long long> touched_;
};

}  // namespace gnbench
