#pragma once
#include "proto/gnbench.grpc.pb.h"
#include "server/service/service_context.h"

namespace gnbench {

// One remote-agent run (see RemoteAgent in proto/gnbench.proto).
grpc::Status HandleRemoteRun(
    const ServiceContext& ctx, grpc::ServerContext& context,
    grpc::ServerReaderWriter<proto::ServerMessage, proto::AgentMessage>* stream);

}  // namespace gnbench
