#pragma once
#include "proto/gnbench.grpc.pb.h"
#include "server/service/agent_stream.h"
#include "server/service/service_context.h"

namespace gnbench {

// One remote-agent run (see RemoteAgent in proto/gnbench.proto).
grpc::Status HandleRemoteRun(const ServiceContext& ctx, const Caller& caller, AgentStream& stream);

}  // namespace gnbench
