#pragma once
// The ray caster as first written, one pixel at a time with every quantity computed where it is
// used: the oracle RayCastRenderer's tiled, tabled version must equal bit for bit
// (raycast_identity_test).
#include "server/sim/depth_image.h"
#include "server/sim/scene.h"

namespace gnbench::testing {

// Renders the camera of a robot at `robot` (a pose the renderer accepts) into `out`.
void ReferenceRayCast(const SceneGeometry& g, const CameraSpec& k, const Pose2& robot,
                      DepthImage& out);

}  // namespace gnbench::testing
