#pragma once
#include <grpcpp/grpcpp.h>

#include "proto/gnbench.pb.h"
#include "server/jobs/area_registry.h"

namespace gnbench {

// Areas.ListAreas: every hosted area with its counts and size, sorted by name.
grpc::Status HandleListAreas(const AreaRegistry& areas, const proto::ListAreasRequest& request,
                             proto::ListAreasResponse* response);

}  // namespace gnbench
