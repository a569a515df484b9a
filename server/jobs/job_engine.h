#pragma once
// What the gRPC layer asks of the job engine: submitting, cancelling, listing, reporting and
// watching jobs, remote runs' episodes, and outside workers' leases. JobManager
// (server/jobs/job_manager.h) is the engine; a handler's unit test may put a fake of this
// interface in its place (tests/service/handlers_test.cc). It holds no gRPC server type.
#include <grpcpp/support/status.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "proto/gnbench.pb.h"
#include "server/eval/episode.h"
#include "server/jobs/job.h"

namespace gnbench {

class JobEngine {
 public:
  virtual ~JobEngine() = default;

  // `quota_key`: whom the job counts against (TokenTable::QuotaKey). `tag`: a leaderboard
  // submission's suite, split, digest, entry and method, stored with the job; only such a job may
  // run on hidden areas.
  virtual grpc::Status Submit(const std::string& owner, const std::string& quota_key,
                              const proto::JobSpec& spec, proto::JobInfo* out,
                              const proto::JobInfo* tag = nullptr) = 0;
  // A remote run: stored and listed like any job, but its episodes are run by the caller.
  virtual grpc::Status CreateRemote(const std::string& owner, const std::string& quota_key,
                                    const proto::JobSpec& spec, std::shared_ptr<Job>* out,
                                    const proto::JobInfo* tag = nullptr) = 0;
  // A remote run's slot, held from its stream's opening to its end: RESOURCE_EXHAUSTED over
  // --max-remote-runs or --max-remote-runs-per-owner.
  virtual grpc::Status AcquireRemoteSlot(const std::string& quota_key) = 0;
  virtual void ReleaseRemoteSlot(const std::string& quota_key) = 0;
  // Stores a remote run's finished episode and tells watchers.
  // Not OK when it could not be stored (the run then fails with StorageStatus's reason).
  virtual grpc::Status FinishRemoteEpisode(const std::shared_ptr<Job>& job, int index,
                                           const EpisodeRecord& record) = 0;
  // Ends a remote run (done, cancelled or failed).
  virtual void EndRemote(const std::shared_ptr<Job>& job, proto::JobState state,
                         const std::string& error) = 0;
  virtual bool IsCancelled(const std::shared_ptr<Job>& job) = 0;
  // Waits up to `wait` for an episode to start; OK with an empty lease when none came. `worker`
  // says where it runs (for people), `holder` is the worker token's name: only it may renew and
  // complete the lease.
  virtual grpc::Status Lease(const std::string& worker, const std::string& holder,
                             std::chrono::milliseconds wait, proto::EpisodeLease* out) = 0;
  // Waits up to `timeout` until an episode is queued for a lease (or the engine stops); whether
  // one is (server/service/lease_waiters.h parks idle polls on it).
  virtual bool WaitForWork(std::chrono::milliseconds timeout) = 0;
  // NOT_FOUND once the lease has expired (or its job ended); PERMISSION_DENIED for another holder.
  virtual grpc::Status Renew(const std::string& lease, const std::string& holder) = 0;
  // Stores the leased episode's result (as the server's threads store theirs), or with `error`
  // puts it back in the queue. ABORTED for an expired lease: the result is dropped;
  // PERMISSION_DENIED for another holder (the lease stays); INVALID_ARGUMENT naming the field for
  // a record that is not the leased episode's or out of range (result_check.h): it runs again.
  virtual grpc::Status Complete(const std::string& lease, const std::string& holder,
                                const proto::EpisodeResult& result, const std::string& error) = 0;
  // OK, or why no work can be stored now (RESOURCE_EXHAUSTED for a full disk, retried each
  // second; UNAVAILABLE for a database deleted or replaced under the server).
  virtual grpc::Status StorageStatus() = 0;
  // `caller` must own the job when `check_owner`.
  virtual grpc::Status Cancel(const std::string& caller, bool check_owner, const std::string& id,
                              proto::JobInfo* out) = 0;
  virtual std::vector<proto::JobInfo> List(const std::string& owner) = 0;
  virtual grpc::Status Report(const std::string& id,
                              std::shared_ptr<const proto::JobReport>* out) = 0;
  // Watching: the job as it stands, then an event per finished episode (from the first), then the
  // end. An ended job comes from the store (with its episodes, by index, when `episodes`).
  virtual grpc::Status Find(const std::string& id, std::shared_ptr<Job>* out,
                            bool episodes = false) = 0;
  // Waits up to `timeout` for episodes after `cursor` or the end of the job. Fills `events`
  // (with the job's counts) and returns true when the job has ended and every event was given.
  virtual bool WaitEvents(const std::shared_ptr<Job>& job, size_t* cursor,
                          std::vector<proto::JobEvent>* events,
                          std::chrono::milliseconds timeout) = 0;
  virtual proto::JobEvent Snapshot(const std::shared_ptr<Job>& job) = 0;
  // The stored episodes of an ended job, with their traces, by index (UNIMPLEMENTED for an
  // engine that keeps none).
  virtual grpc::Status StoredEpisodes(const std::string& id,
                                      std::vector<proto::EpisodeResult>* out) {
    (void)id;
    (void)out;
    return {grpc::StatusCode::UNIMPLEMENTED, "this job engine stores no episodes"};
  }
};

}  // namespace gnbench
