#include "server/replay/replay_data.h"

#include <algorithm>
#include <stdexcept>

#include "server/area/depth_colour.h"
#include "server/area/draw.h"
#include "server/sim/depth_image.h"
#include "server/sim/depth_renderer.h"

namespace gnbench {

int ReplayMapScale(const Area& area) { return std::max(area.rows, area.cols) * 2 > 1600 ? 1 : 2; }

RgbImage ReplayMap(const Area& area) {
  DrawOptions options;
  options.scale = ReplayMapScale(area);
  options.graph = false;
  return DrawArea(area, options);
}

proto::Replay BuildReplay(const Area& area, const NavTask& task,
                          const proto::EpisodeResult& episode) {
  const ResolvedTask resolved = ResolveTask(area, task);
  if (!resolved.error.empty())
    throw std::invalid_argument("task " + std::to_string(task.id) + ": " + resolved.error);
  proto::Replay r;
  r.set_index(episode.index());
  r.set_area(area.name);
  for (const Node& n : area.topo.nodes) {
    proto::ReplayNode* p = r.add_nodes();
    p->set_name(n.name);
    p->set_x(n.world.x());
    p->set_y(n.world.y());
  }
  for (int n : resolved.plan.nodes) r.add_plan(n);
  for (Behavior b : resolved.plan.behaviors) r.add_behaviors(BehaviorName(b));
  r.set_origin_x(area.meta.origin_x);
  r.set_origin_y(area.meta.origin_y);
  r.set_resolution(area.resolution());
  r.set_rows(area.rows);
  r.set_scale(ReplayMapScale(area));
  r.set_map_width(area.cols * r.scale());
  r.set_map_height(area.rows * r.scale());
  r.set_step_seconds(0.2);
  *r.mutable_episode() = episode;
  if (episode.outcome() != "success" && episode.trace_size() > 0) {
    r.set_failed_step(episode.trace(episode.trace_size() - 1).step());
    // The edge it was on: from the last plan node it validly reached (the goal's edge at most).
    const int edges = static_cast<int>(resolved.plan.behaviors.size());
    const int edge = std::clamp(episode.last_valid_index(), 0, std::max(0, edges - 1));
    r.set_failed_edge(edge);
    if (edges > 0) r.set_failed_behavior(BehaviorName(resolved.plan.behaviors[edge]));
  }
  return r;
}

proto::FailedEpisode FailureOf(const proto::Replay& replay) {
  const proto::EpisodeResult& e = replay.episode();
  proto::FailedEpisode f;
  f.set_index(e.index());
  f.set_task_id(e.task_id());
  f.set_area(e.area());
  f.set_outcome(e.outcome());
  f.set_reason(e.reason());
  f.set_step(replay.failed_step());
  f.set_edge(replay.failed_edge());
  f.set_behavior(replay.failed_behavior());
  const int edge = replay.failed_edge();
  if (edge + 1 < replay.plan_size()) {
    f.set_from_node(replay.nodes(replay.plan(edge)).name());
    f.set_to_node(replay.nodes(replay.plan(edge + 1)).name());
  }
  return f;
}

RgbImage DepthPreviewAt(const std::shared_ptr<const CompiledScene>& scene, const Pose2& pose,
                        const CameraSpec& camera) {
  RayCastRenderer renderer(scene, camera);
  DepthImage image;
  renderer.Render(pose, image);
  return DepthPreviewOfMillimetres(DepthToMillimetres(image), camera.clip);
}

}  // namespace gnbench
