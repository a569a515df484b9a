#pragma once
// What an episode's replay is drawn from (proto::Replay): the area's nodes, the plan, the map
// picture's frame and the stored episode with its trace; the failure's step and edge; the map
// picture itself and the depth preview of a step. One source for the page's replay (server/web),
// the offline HTML (offline_html.h) and the films (film.h).
#include <memory>

#include "proto/gnbench.pb.h"
#include "server/area/area.h"
#include "server/area/image_io.h"
#include "server/eval/task.h"
#include "server/sim/camera.h"
#include "server/sim/scene.h"

namespace gnbench {

// The map picture's pixels per cell: 2, or 1 for an area whose picture would pass 1600 pixels.
int ReplayMapScale(const Area& area);
// The area at ReplayMapScale, without its graph: one picture for all of its episodes (the replay
// draws the plan and the path over it).
RgbImage ReplayMap(const Area& area);
// `episode` must hold its trace (an episode that never ran has none). Throws
// std::invalid_argument when the task does not resolve on `area`.
proto::Replay BuildReplay(const Area& area, const NavTask& task,
                          const proto::EpisodeResult& episode);
// The gallery's entry of a failed replay (its failed_step is set).
proto::FailedEpisode FailureOf(const proto::Replay& replay);
// The colour preview of the depth the robot saw at `pose` (the episode's renderer, RayCastRenderer,
// through millimetres: what gnbench render --preview writes for that pose).
RgbImage DepthPreviewAt(const std::shared_ptr<const CompiledScene>& scene, const Pose2& pose,
                        const CameraSpec& camera = {});

}  // namespace gnbench
