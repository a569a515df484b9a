#pragma once
// The expert: the benchmark's upper bound and the learned agents' data collector. It uses the
// ground-truth pose and the annotator: it searches for a path that the annotator keeps on the plan
// at every state, smooths it with Ceres where the smoothed path stays plan-consistent, and tracks
// it within the robot's speed caps.
#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

#include "server/eval/agent.h"
#include "server/eval/annotator.h"

namespace gnbench {

struct PathSearchOptions {
  double clearance = 0.2;        // metres from a lattice point's cell centre to the nearest non-free cell
  int lattice_step = 2;          // map cells between lattice points (0.1 m on 0.05 m maps)
  double turn_cost = 0.08;       // metres-equivalent per 22.5 degrees turned in place
  double wall_cost = 1.5;        // extra cost per metre driven where clearance is below 0.45 m
  int max_expansions = 4000000;
  // A state is entered only when the annotator keeps the plan also for headings this far to
  // either side, so that tracking errors do not flip the node; when no such path exists the search
  // is repeated without the margin (the protocol ceiling is decided by that plain search).
  // 14 degrees: together the margins of neighbouring headings (up to 26.6 degrees apart) cover
  // every heading an in-place turn passes.
  double heading_margin = 14.0 * 3.14159265358979323846 / 180.0;
  // The dataset annotator's neighbour rule as the protocol (see RunnerOptions::protocol).
  bool neighbour_rule = false;
};

struct PathSearchResult {
  bool found = false;
  bool robust = false;                  // found with the heading margin
  std::vector<Eigen::Vector2d> points;  // lattice points, start ... goal
  std::vector<double> headings;         // heading at each point (the direction of travel into it)
  std::vector<int> turns;               // in-place turn at each point: steps of the 16 headings, signed
  int expansions = 0;
};

// Search over (lattice point, 16 headings) states: moves forward along the heading (16-connected
// lattice moves) or turns in place by one heading step; a state may be entered only where the
// annotator puts the robot on a plan node (or on no node); the search ends in a state annotated
// as the goal. Whether it finds a path decides the task's protocol ceiling.
class PlanConsistentSearch {
 public:
  PlanConsistentSearch(const Area& area, const NodeAnnotator& annotator, const PathSearchOptions& options = {});
  // Tries with the heading margin first, then without.
  PathSearchResult Find(const Plan& plan, const Pose2& start);
  void set_neighbour_rule(bool on) { options_.neighbour_rule = on; }
  PathSearchResult FindWithMargin(const Plan& plan, const Pose2& start, bool margin);

  static double HeadingOf(int k);

 private:
  int Annotation(int lattice, int k);  // cached annotator node of a state
  // Cached: the annotator's nodes at heading k - margin and k + margin (-3 not computed).
  std::pair<int, int> MarginAnnotations(int lattice, int k);
  struct MoveNodes;
  const MoveNodes& Move(int lattice, int k);
  const Area& area_;
  const NodeAnnotator& annotator_;
  PathSearchOptions options_;
  int rows_ = 0, cols_ = 0;  // lattice size
  std::vector<uint8_t> free_;
  std::vector<float> clearance_;
  std::vector<int16_t> annotation_;  // per state, -3 = not computed
  std::vector<int16_t> margin_lo_, margin_hi_;
  // Per (lattice point, heading): the distinct annotator nodes met along the forward move, at
  // its heading (plain) and also with the heading margin and 3 cm to either side (robust);
  // kMixed when more than four differ, -3 when not computed.
  struct MoveNodes {  // declared above
    std::array<int16_t, 4> plain{-3, -3, -3, -3};
    std::array<int16_t, 4> robust{-3, -3, -3, -3};
    bool computed = false;
  };
  std::vector<MoveNodes> moves_;
  std::vector<float> dense_cost_;
  std::vector<long long> dense_parent_;
  std::vector<long long> touched_;
};

// Least-squares elastic band (Ceres): smoothness of second differences, clearance from the
// distance transform (Ceres' bicubic interpolator over the area's clearance grid), and a pull
// towards the original points. Endpoints stay fixed.
std::vector<Eigen::Vector2d> SmoothPath(const Area& area, const std::vector<Eigen::Vector2d>& points,
                                        double anchor_weight);

class ExpertAgent : public Agent {
 public:
  // smooth: try the Ceres-smoothed band; pursuit: try the pursuit law on it (see Track).
  explicit ExpertAgent(const PathSearchOptions& options = {}, bool smooth = true, bool pursuit = true);
  std::string name() const override { return "expert"; }
  AgentNeeds needs() const override { return {false, true, false}; }
  void Reset(const EpisodeContext& context) override;
  Action Act(const Observation& observation) override;
  std::optional<bool> consistent_path_exists() const override { return found_; }
  // The path being tracked (for pictures and tests).
  const std::vector<Eigen::Vector2d>& path() const { return path_; }
  bool smoothed() const { return smoothed_; }
  // Whether the pursuit law tracks it (else segment tracking).
  bool pursuit() const { return pursuit_; }

 private:
  // The controller: (v, w) for the robot at `pose` along path_, advancing target_. Two laws:
  // pursuit (pursuit_ true): steer towards the point 0.35 m ahead along the path, the speed
  // falling linearly to zero as the heading error grows to 45 degrees, turning in place only
  // beyond; segment tracking: drive along the segment, turning in place where the heading error
  // exceeds 12 degrees (every bend of the path a stop).
  Action Track(const Pose2& pose);
  Action Pursue(const Pose2& pose);
  // Advances target_ past zero-length segments and those whose end the robot at `pos` has passed
  // or is within 1 cm of (measured from the segment's start when the robot is behind it and
  // behind_is_start); false at the end of the path.
  bool NextSegment(const Eigen::Vector2d& pos, bool behind_is_start);
  // Drives the controller on the robot's kinematics (what Sim::Step integrates) from `start`
  // until the annotator says goal: true when every step stays on the plan with clearance.
  bool DryRun(const EpisodeContext& ctx, const std::vector<int>& plan_index);
  PathSearchOptions options_;
  bool smooth_;
  bool try_pursuit_;
  const Area* area_ = nullptr;
  std::unique_ptr<PlanConsistentSearch> search_;
  std::optional<bool> found_;
  bool smoothed_ = false;
  bool pursuit_ = false;
  bool neighbour_ = false;
  std::vector<Eigen::Vector2d> path_;
  std::vector<int> turns_;    // per path point: the direction the search turned in place there
  double final_heading_ = 0;  // the search's last state may be a turn in place at the end
  size_t target_ = 0;         // index of the path point being driven to
};

}  // namespace gnbench
