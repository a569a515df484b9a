#include "server/service/handlers/cancel_handler.h"

#include "server/jobs/redact.h"

namespace gnbench {

grpc::Status HandleCancel(const ServiceContext& ctx, const Caller& caller,
                          const proto::CancelRequest& request, proto::CancelResponse* response) {
  std::string name;
  if (grpc::Status s = ctx.tokens.Authenticate(caller, &name); !s.ok()) return s;
  if (request.job().empty()) return {grpc::StatusCode::INVALID_ARGUMENT, "job: empty"};
  grpc::Status s =
      ctx.jobs.Cancel(name, ctx.tokens.enabled(), request.job(), response->mutable_job());
  Redact(ctx.areas, response->mutable_job());
  return s;
}

}  // namespace gnbench
