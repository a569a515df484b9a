#pragma once
#include "proto/gnbench.grpc.pb.h"
#include "server/service/service_context.h"

namespace gnbench {

grpc::Status HandleSubmit(const ServiceContext& ctx, const Caller& caller,
                          const proto::SubmitRequest& request, proto::SubmitResponse* response);

}  // namespace gnbench
