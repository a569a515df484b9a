#pragma once
#include <grpcpp/grpcpp.h>

#include "proto/gnbench.pb.h"
#include "server/service/area_registry.h"

namespace gnbench {

// Areas.GetArea: metadata, rooms and the topological map; the map picture on request.
grpc::Status HandleGetArea(const AreaRegistry& areas, const proto::GetAreaRequest& request,
                           proto::GetAreaResponse* response);

}  // namespace gnbench
