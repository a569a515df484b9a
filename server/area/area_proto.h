#pragma once
// Conversion of the area model to the shared schema (proto/gnbench.proto).
#include "proto/gnbench.pb.h"
#include "server/area/area.h"

namespace gnbench {

proto::AreaInfo ToProto(const Area& area);
// JSON of a message, fields in schema order, enums by name, defaults printed.
std::string ToJson(const google::protobuf::Message& message);

}  // namespace gnbench
