#include "server/service/handlers/cancel_handler.h"

#include "server/jobs/redact.h"

namespace gnbench {

grpc::Status HandleCancel(const ServiceContext& ctx, const grpc::ServerContext& context,
                          const proto::CancelRequest& request, proto::CancelResponse* response) {
  std::string caller;
  if (grpc::Status s = ctx.tokens.Authenticate(context, &caller); !s.ok()) return s;
  if (request.job().empty()) return {grpc::StatusCode::INVALID_ARGUMENT, "job: empty"};
  grpc::Status s =
      ctx.jobs.Cancel(caller, ctx.tokens.enabled(), request.job(), response->mutable_job());
  Redact(ctx.areas, response->mutable_job());
  return s;
}

}  // namespace gnbench
