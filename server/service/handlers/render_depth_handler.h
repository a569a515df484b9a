#pragma once
#include <grpcpp/grpcpp.h>

#include "proto/gnbench.pb.h"
#include "server/jobs/area_registry.h"

namespace gnbench {

// Areas.RenderDepth: the robot's depth image at a pose (the fast renderer), as uint16 mm.
grpc::Status HandleRenderDepth(const AreaRegistry& areas, int max_image_side,
                               const proto::RenderDepthRequest& request,
                               proto::DepthImage* response);

}  // namespace gnbench
