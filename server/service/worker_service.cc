#include "server/service/worker_service.h"

#include <algorithm>
#include <chrono>

namespace gnbench {

grpc::Status WorkerService::Check(const Caller& caller, std::string* name) const {
  if (!tokens_.enabled()) {
    return {grpc::StatusCode::PERMISSION_DENIED,
            "workers: this server takes no workers (start it with --worker-tokens FILE or "
            "--executor slurm)"};
  }
  return tokens_.Authenticate(caller, name);
}

grpc::Status WorkerService::CheckLease(const Caller& caller, const proto::LeaseRequest& request,
                                       std::string* where, std::string* name,
                                       std::chrono::milliseconds* wait) const {
  if (grpc::Status s = Check(caller, name); !s.ok()) return s;
  if (request.worker().size() > 200)
    return {grpc::StatusCode::INVALID_ARGUMENT, "lease: worker: longer than 200 characters"};
  if (!(request.wait_s() >= 0 && request.wait_s() <= 30))
    return {grpc::StatusCode::INVALID_ARGUMENT, "lease: wait_s: must be 0 to 30 seconds"};
  *where = request.worker().empty() ? "worker " + *name : request.worker();
  *wait = std::chrono::milliseconds(static_cast<long>(request.wait_s() * 1000));
  return grpc::Status::OK;
}

grpc::Status WorkerService::Lease(const Caller& caller, const proto::LeaseRequest& request,
                                  proto::EpisodeLease* response) {
  std::string where, name;
  std::chrono::milliseconds wait{0};
  if (grpc::Status s = CheckLease(caller, request, &where, &name, &wait); !s.ok()) return s;
  return jobs_.Lease(where, name, wait, response);
}

grpc::Status WorkerService::Renew(const Caller& caller, const proto::RenewRequest& request) {
  std::string name;
  if (grpc::Status s = Check(caller, &name); !s.ok()) return s;
  return jobs_.Renew(request.lease(), name);
}

grpc::Status WorkerService::Complete(const Caller& caller, const proto::CompleteRequest& request) {
  std::string name;
  if (grpc::Status s = Check(caller, &name); !s.ok()) return s;
  if (request.error().size() > 4000)
    return {grpc::StatusCode::INVALID_ARGUMENT, "complete: error: longer than 4000 characters"};
  return jobs_.Complete(request.lease(), name, request.result(), request.error());
}

grpc::ServerUnaryReactor* WorkerService::Lease(grpc::CallbackServerContext* context,
                                               const proto::LeaseRequest* request,
                                               proto::EpisodeLease* response) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  std::string where, name;
  std::chrono::milliseconds wait{0};
  grpc::Status s = CheckLease(CallerOf(*context), *request, &where, &name, &wait);
  if (s.ok()) s = jobs_.Lease(where, name, std::chrono::milliseconds(0), response);
  if (!s.ok() || !response->lease().empty() || wait.count() == 0) {
    reactor->Finish(s);
  } else {  // nothing queued: the poll waits parked, on no thread
    waiters_.Park({reactor, context, where, name, response, LeaseWaiters::Clock::now() + wait});
  }
  return reactor;
}

grpc::Status WorkerService::Renew(grpc::ServerContext* context, const proto::RenewRequest* request,
                                  proto::RenewResponse*) {
  return Renew(CallerOf(*context), *request);
}

grpc::Status WorkerService::Complete(grpc::ServerContext* context,
                                     const proto::CompleteRequest* request,
                                     proto::CompleteResponse*) {
  return Complete(CallerOf(*context), *request);
}

}  // namespace gnbench
