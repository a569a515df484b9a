#pragma once
#include "proto/gnbench.grpc.pb.h"
#include "server/service/service_context.h"

namespace gnbench {

// Streams the job's events until it ends or the client goes; a slow client only slows its own
// stream (episodes are stored and other calls answered meanwhile).
grpc::Status HandleWatch(const ServiceContext& ctx, grpc::ServerContext& context,
                         const proto::WatchRequest& request,
                         grpc::ServerWriter<proto::JobEvent>* writer);

}  // namespace gnbench
