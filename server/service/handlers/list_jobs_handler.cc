#include "server/service/handlers/list_jobs_handler.h"

namespace gnbench {

grpc::Status HandleListJobs(const ServiceContext& ctx, const proto::ListJobsRequest& request,
                            proto::ListJobsResponse* response) {
  for (proto::JobInfo& j : ctx.jobs.List(request.owner())) *response->add_jobs() = std::move(j);
  return grpc::Status::OK;
}

}  // namespace gnbench
