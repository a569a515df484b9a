#pragma once
// The Workers service (proto/gnbench.proto): gnbench-worker processes, the server's Slurm jobs
// among them, lease episodes from the job queue, renew the lease while they run one, and return
// the record. Only worker tokens (--worker-tokens, or the token the server gives its own Slurm
// workers) are accepted here; users' tokens are refused. Lease runs on gRPC's callback API: a
// poll waiting for work holds no server thread (lease_waiters.h).
#include <grpcpp/grpcpp.h>

#include "proto/gnbench.grpc.pb.h"
#include "server/jobs/job_engine.h"
#include "server/service/auth.h"
#include "server/service/lease_waiters.h"

namespace gnbench {

class WorkerService final
    : public proto::Workers::WithCallbackMethod_Lease<proto::Workers::Service> {
 public:
  WorkerService(JobEngine& jobs, const TokenTable& worker_tokens)
      : jobs_(jobs), tokens_(worker_tokens), waiters_(jobs) {}
  grpc::ServerUnaryReactor* Lease(grpc::CallbackServerContext* context,
                                  const proto::LeaseRequest* request,
                                  proto::EpisodeLease* response) override;
  grpc::Status Renew(grpc::ServerContext* context, const proto::RenewRequest* request,
                     proto::RenewResponse* response) override;
  grpc::Status Complete(grpc::ServerContext* context, const proto::CompleteRequest* request,
                        proto::CompleteResponse* response) override;
  // The handlers, for a caller (what the overrides above call; in-process tests call them). This
  // Lease waits on the calling thread; the callback one parks its wait.
  grpc::Status Lease(const Caller& caller, const proto::LeaseRequest& request,
                     proto::EpisodeLease* response);
  grpc::Status Renew(const Caller& caller, const proto::RenewRequest& request);
  grpc::Status Complete(const Caller& caller, const proto::CompleteRequest& request);

 private:
  // The worker's token name, or UNAUTHENTICATED / PERMISSION_DENIED; a table with no token
  // refuses every call.
  grpc::Status Check(const Caller& caller, std::string* name) const;
  // Lease's checks: where it runs, the token's name and the wait.
  grpc::Status CheckLease(const Caller& caller, const proto::LeaseRequest& request,
                          std::string* where, std::string* name,
                          std::chrono::milliseconds* wait) const;

 public:
  // Answers the parked polls UNAVAILABLE; before the gRPC server shuts down.
  void StopLeases() { waiters_.Stop(); }
  size_t parked_leases() const { return waiters_.parked(); }

 private:
  JobEngine& jobs_;
  const TokenTable& tokens_;
  LeaseWaiters waiters_;
};

}  // namespace gnbench
