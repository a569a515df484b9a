#pragma once
#include "proto/gnbench.grpc.pb.h"
#include "server/service/service_context.h"

namespace gnbench {

grpc::Status HandleCancel(const ServiceContext& ctx, const Caller& caller,
                          const proto::CancelRequest& request, proto::CancelResponse* response);

}  // namespace gnbench
