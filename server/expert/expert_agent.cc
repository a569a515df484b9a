#include "server/expert/expert_agent.h"

#include <stdexcept>

#include "server/sim/robot.h"

namespace gnbench {

ExpertAgent::ExpertAgent(const ExpertOptions& options)
    : options_(options), controller_(options.controller) {}

void ExpertAgent::Reset(const EpisodeContext& ctx) {
  if (!ctx.annotator) throw std::logic_error("expert: needs the annotator");
  // The search caches the annotation of every lattice state: a new area or another protocol's
  // annotator (its room rule) makes a new one.
  if (area_ != ctx.area || annotator_ != ctx.annotator || !search_) {
    area_ = ctx.area;
    annotator_ = ctx.annotator;
    search_ = std::make_unique<PlanConsistentSearch>(*ctx.area, *ctx.annotator, options_.search);
  }
  search_->set_neighbour_rule(ctx.neighbour_protocol);
  neighbour_ = ctx.neighbour_protocol;
  const PathSearchResult r = search_->Find(*ctx.plan, ctx.start_pose);
  std::vector<int> plan_index(ctx.area->topo.nodes.size(), -1);
  for (size_t i = 0; i < ctx.plan->nodes.size(); ++i) {
    plan_index[ctx.plan->nodes[i]] = static_cast<int>(i);
  }
  // Where the protocol judges the start pose (before any pose was on the plan, so without the
  // room fallback), a start annotated off the plan leaves no plan-consistent path at all.
  bool start_ok = true;
  if (ctx.start_judged) {
    const int n =
        neighbour_ ? ctx.annotator->AnnotateWithNeighbourRule(ctx.start_pose, ctx.start_node, false)
                   : ctx.annotator->Annotate(ctx.start_pose, false);
    start_ok = n < 0 || plan_index[n] >= 0;
  }
  found_ = r.found && start_ok;
  smoothed_ = false;
  controller_.SetPath({}, {}, 0.0);
  controller_.set_target(0);
  controller_.set_law(ControlLaw::kSegments);
  if (!*found_) return;
  // Prefer the smoothed band tracked by pursuit, whose commands change continuously with the
  // state (what the behaviour networks learn from), then the band by segment tracking, when a dry
  // run of the controller along it keeps the plan; else the lattice path as it is. On the band
  // only the first in-place turn (from the start heading) is the search's.
  if (options_.smooth) {
    for (bool pursuit : {true, false}) {
      if (pursuit && !options_.pursuit) continue;
      for (double anchor : options_.anchor_weights) {
        ElasticBandOptions band = options_.band;
        band.anchor_weight = anchor;
        std::vector<Eigen::Vector2d> points = SmoothPath(*ctx.area, r.points, band);
        std::vector<int> turns(points.size(), 0);
        turns[0] = r.turns[0];
        controller_.SetPath(std::move(points), std::move(turns), r.headings.back());
        controller_.set_law(pursuit ? ControlLaw::kPursuit : ControlLaw::kSegments);
        if (DryRun(ctx, plan_index)) {
          smoothed_ = true;
          break;
        }
      }
      if (smoothed_) break;
    }
  }
  if (!smoothed_) {
    controller_.set_law(ControlLaw::kSegments);
    controller_.SetPath(r.points, r.turns, r.headings.back());
  }
}

bool ExpertAgent::DryRun(const EpisodeContext& ctx, const std::vector<int>& plan_index) {
  const size_t saved_target = controller_.target();
  Pose2 p = ctx.start_pose;
  const int goal = ctx.plan->nodes.back();
  bool ok = false;
  int labelled = ctx.start_node;
  for (int step = 0; step < options_.dry_run_steps; ++step) {
    const Command c = controller_.Track(p);
    p = IntegrateFreeSpace(p, c.v, c.w);
    if (ctx.area->ClearanceAt({p.x, p.y}) < RobotSpec::kRadius + options_.dry_run_margin) break;
    int n = neighbour_ ? ctx.annotator->AnnotateWithNeighbourRule(p, labelled)
                       : ctx.annotator->Annotate(p);
    if (n == NodeAnnotator::kUnlabelled) n = NodeAnnotator::kNone;
    if (n >= 0) labelled = n;
    if (n >= 0 && plan_index[n] < 0) break;
    if (n == goal) {
      ok = true;
      break;
    }
    if (c.v == 0 && c.w == 0) break;  // finished without reaching the goal
  }
  controller_.set_target(saved_target);
  return ok;
}

Action ExpertAgent::Act(const Observation& obs) {
  // No plan-consistent path: stay put (the episode fails).
  if (controller_.path().size() < 2 || !obs.pose) return {};
  const Command c = controller_.Track(*obs.pose);
  Action a;
  a.v = c.v;
  a.w = c.w;
  return a;
}

}  // namespace gnbench
