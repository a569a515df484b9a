#pragma once
// The Workers service (proto/gnbench.proto): gnbench-worker processes, the server's Slurm jobs
// among them, lease episodes from the job queue, renew the lease while they run one, and return
// the record. Only worker tokens (--worker-tokens, or the token the server gives its own Slurm
// workers) are accepted here; users' tokens are refused.
#include <grpcpp/grpcpp.h>

#include "proto/gnbench.grpc.pb.h"
#include "server/jobs/job_manager.h"
#include "server/service/auth.h"

namespace gnbench {

class WorkerService final : public proto::Workers::Service {
 public:
  WorkerService(JobManager& jobs, const TokenTable& worker_tokens)
      : jobs_(jobs), tokens_(worker_tokens) {}
  grpc::Status Lease(grpc::ServerContext* context, const proto::LeaseRequest* request,
                     proto::EpisodeLease* response) override;
  grpc::Status Renew(grpc::ServerContext* context, const proto::RenewRequest* request,
                     proto::RenewResponse* response) override;
  grpc::Status Complete(grpc::ServerContext* context, const proto::CompleteRequest* request,
                        proto::CompleteResponse* response) override;

 private:
  // The worker's token name, or UNAUTHENTICATED / PERMISSION_DENIED; a table with no token
  // refuses every call.
  grpc::Status Check(const grpc::ServerContext& context, std::string* name) const;
  JobManager& jobs_;
  const TokenTable& tokens_;
};

}  // namespace gnbench
