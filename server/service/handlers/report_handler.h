#pragma once
#include "proto/gnbench.grpc.pb.h"
#include "server/service/service_context.h"

namespace gnbench {

grpc::Status HandleReport(const ServiceContext& ctx, const Caller& caller,
                          const proto::ReportRequest& request, proto::JobReport* response);

}  // namespace gnbench
