#include "server/service/handlers/list_jobs_handler.h"

#include "server/jobs/redact.h"

namespace gnbench {

grpc::Status HandleListJobs(const ServiceContext& ctx, const Caller& caller,
                            const proto::ListJobsRequest& request,
                            proto::ListJobsResponse* response) {
  std::string reader;
  if (grpc::Status s = AuthorizeRead(ctx, caller, nullptr, &reader); !s.ok()) return s;
  std::string owner = request.owner();
  if (!reader.empty()) {
    if (!owner.empty() && owner != reader) {
      return {grpc::StatusCode::PERMISSION_DENIED,
              "owner: " + reader + " may list only their own jobs (reads are private here)"};
    }
    owner = reader;
  }
  for (proto::JobInfo& j : ctx.jobs.List(owner)) {
    Redact(ctx.areas, &j);
    *response->add_jobs() = std::move(j);
  }
  return grpc::Status::OK;
}

}  // namespace gnbench
