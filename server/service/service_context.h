#pragma once
// What every handler of the Benchmark and RemoteAgent services works with.
#include "server/jobs/area_registry.h"
#include "server/jobs/job_engine.h"
#include "server/jobs/job_spec.h"
#include "server/service/auth.h"

namespace gnbench {

class Submissions;  // server/leaderboard/submissions.h

struct ServiceContext {
  const AreaRegistry& areas;
  JobEngine& jobs;
  const TokenTable& tokens;
  const ServerLimits& limits;
  // --private-reads: reading calls (ListJobs, Watch, GetReport) need a token and see only the
  // caller's own jobs. Off, reads are open (the single-user default).
  bool private_reads = false;
  // The leaderboard, for remote runs that name a suite (nullptr: no suites).
  Submissions* submissions = nullptr;
};

// Who may read `job` (nullptr: a listing): OK when reads are open; else the caller's token name
// in `reader`, and PERMISSION_DENIED for another owner's job.
inline grpc::Status AuthorizeRead(const ServiceContext& ctx, const Caller& caller,
                                  const proto::JobInfo* job, std::string* reader) {
  reader->clear();
  if (!ctx.private_reads) return grpc::Status::OK;
  if (grpc::Status s = ctx.tokens.Authenticate(caller, reader); !s.ok()) return s;
  if (job && job->owner() != *reader) {
    return {grpc::StatusCode::PERMISSION_DENIED,
            "job: " + job->id() + " is not " + *reader + "'s (reads are private on this server)"};
  }
  return grpc::Status::OK;
}

}  // namespace gnbench
