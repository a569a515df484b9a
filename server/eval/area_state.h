#pragma once
// What an EpisodeExecutor keeps per area (internal to server/eval): the annotators, the simulation
// and the renderers, built once and reused by every episode of the area that worker runs.
#include <memory>

#include "server/eval/annotator.h"
#include "server/eval/executor.h"
#include "server/sim/depth_renderer.h"
#include "server/sim/sim.h"

namespace gnbench {

inline bool SameCamera(const CameraSpec& a, const CameraSpec& b) {
  return a.width == b.width && a.height == b.height && a.hfov_deg == b.hfov_deg && a.clip == b.clip;
}

struct EpisodeExecutor::AreaState {
  explicit AreaState(const AreaScene& w)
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

}  // namespace gnbench
