#pragma once
#include <grpcpp/grpcpp.h>

#include "proto/gnbench.pb.h"
#include "server/jobs/area_registry.h"

namespace gnbench {

// Areas.GetArea: metadata, rooms and the topological map; the map picture on request. Of a
// hidden area only TopologyOnly, and no picture (PERMISSION_DENIED).
grpc::Status HandleGetArea(const AreaRegistry& areas, const proto::GetAreaRequest& request,
                           proto::GetAreaResponse* response);

// An area's name and topological map (node names, kinds, categories, rooms' names, sizes; edges
// and their behaviours) without a coordinate, heading, length, room polygon or size in metres.
proto::AreaInfo TopologyOnly(const proto::AreaInfo& full);

}  // namespace gnbench
