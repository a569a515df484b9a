#pragma once
// The expert: the benchmark's upper bound and the learned agents' data collector. It uses the
// ground-truth pose and the annotator: it searches for a path that the annotator keeps on the plan
// at every state (lattice_search.h), smooths it with the elastic band (elastic_band.h) where a dry
// run of the controller along the band stays plan-consistent, and tracks it within the robot's
// speed caps (path_controller.h).
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <vector>

#include "server/eval/agent.h"
#include "server/eval/annotator.h"
#include "server/expert/elastic_band.h"
#include "server/expert/lattice_search.h"
#include "server/expert/path_controller.h"

namespace gnbench {

struct ExpertOptions {
  PathSearchOptions search;
  ElasticBandOptions band;
  PathControllerOptions controller;
  bool smooth = true;   // try the elastic band (else the lattice path as it is)
  bool pursuit = true;  // try the pursuit law on the band (else segment tracking only)
  // The band's anchor weights tried in turn, the loosest first.
  std::vector<double> anchor_weights = {0.3, 1.0};
  // The dry run: at most this many control periods, failing where the clearance falls below the
  // robot's radius plus dry_run_margin.
  int dry_run_steps = 4000;
  double dry_run_margin = 0.03;  // m
};

class ExpertAgent : public Agent, public PlanFeasibility {
 public:
  explicit ExpertAgent(const ExpertOptions& options = {});
  std::string name() const override { return "expert"; }
  AgentNeeds needs() const override { return {false, true, false}; }
  void Reset(const EpisodeContext& context) override;
  Action Act(const Observation& observation) override;
  std::optional<bool> consistent_path_exists() const override { return found_; }
  // The path being tracked (for pictures and tests).
  const std::vector<Eigen::Vector2d>& path() const { return controller_.path(); }
  bool smoothed() const { return smoothed_; }
  // Whether the pursuit law tracks it (else segment tracking).
  bool pursuit() const { return controller_.law() == ControlLaw::kPursuit; }

 private:
  // Drives the controller on the robot's kinematics (IntegrateFreeSpace, what Sim::Step
  // integrates) from the start until the annotator says goal: true when every step stays on the
  // plan with clearance.
  bool DryRun(const EpisodeContext& ctx, const std::vector<int>& plan_index);
  ExpertOptions options_;
  const Area* area_ = nullptr;
  const NodeAnnotator* annotator_ = nullptr;
  std::unique_ptr<PlanConsistentSearch> search_;
  std::optional<bool> found_;
  bool smoothed_ = false;
  bool neighbour_ = false;
  PathController controller_;
};

}  // namespace gnbench
