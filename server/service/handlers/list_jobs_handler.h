#pragma once
#include "proto/gnbench.grpc.pb.h"
#include "server/service/service_context.h"

namespace gnbench {

grpc::Status HandleListJobs(const ServiceContext& ctx, const Caller& caller,
                            const proto::ListJobsRequest& request,
                            proto::ListJobsResponse* response);

}  // namespace gnbench
