#include "server/service/handlers/report_handler.h"

#include "server/jobs/redact.h"

namespace gnbench {

grpc::Status HandleReport(const ServiceContext& ctx, const Caller& caller,
                          const proto::ReportRequest& request, proto::JobReport* response) {
  if (request.job().empty()) return {grpc::StatusCode::INVALID_ARGUMENT, "job: empty"};
  if (ctx.private_reads) {
    std::shared_ptr<Job> job;
    if (grpc::Status s = ctx.jobs.Find(request.job(), &job); !s.ok()) return s;
    const proto::JobInfo info = ctx.jobs.Snapshot(job).job();
    std::string reader;
    if (grpc::Status s = AuthorizeRead(ctx, caller, &info, &reader); !s.ok()) return s;
  }
  std::shared_ptr<const proto::JobReport> report;
  if (grpc::Status s = ctx.jobs.Report(request.job(), &report); !s.ok()) return s;
  *response = *report;
  Redact(ctx.areas, response);
  return grpc::Status::OK;
}

}  // namespace gnbench
