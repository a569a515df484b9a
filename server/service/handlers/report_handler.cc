#include "server/service/handlers/report_handler.h"

namespace gnbench {

grpc::Status HandleReport(const ServiceContext& ctx, const proto::ReportRequest& request,
                          proto::JobReport* response) {
  if (request.job().empty()) return {grpc::StatusCode::INVALID_ARGUMENT, "job: empty"};
  std::shared_ptr<const proto::JobReport> report;
  if (grpc::Status s = ctx.jobs.Report(request.job(), &report); !s.ok()) return s;
  *response = *report;
  return grpc::Status::OK;
}

}  // namespace gnbench
