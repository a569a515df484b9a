#include "server/service/handlers/submit_handler.h"

namespace gnbench {

grpc::Status HandleSubmit(const ServiceContext& ctx, const Caller& caller,
                          const proto::SubmitRequest& request, proto::SubmitResponse* response) {
  std::string owner;
  if (grpc::Status s = ctx.tokens.Authenticate(caller, &owner); !s.ok()) return s;
  if (!request.has_spec()) return {grpc::StatusCode::INVALID_ARGUMENT, "spec: missing"};
  return ctx.jobs.Submit(owner, ctx.tokens.QuotaKey(caller, owner), request.spec(),
                         response->mutable_job());
}

}  // namespace gnbench
