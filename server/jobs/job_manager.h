#pragma once
// Jobs: the queue, the pool of K workers (each with its own simulation state) that runs the
// episodes of every queued job, round-robin across jobs so that several jobs share the workers
// fairly, and the events watchers receive. Every finished episode is committed to the store
// before anyone hears of it; a restarted server resumes unfinished jobs from the store.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "proto/gnbench.pb.h"
#include "server/agents/registry.h"
#include "server/jobs/area_registry.h"
#include "server/jobs/job.h"
#include "server/jobs/job_engine.h"
#include "server/jobs/job_spec.h"
#include "server/jobs/job_store.h"

namespace gnbench {

class JobManager : public JobEngine {
 public:
  using Log = std::function<void(const std::string&)>;
  // `weights_dir`: where submitted weight sets live, one folder per JobInfo.weights digest.
  JobManager(const AreaRegistry& areas, const AgentRegistry& agents, JobStore& store,
             const ServerLimits& limits, int workers, Log log, std::string weights_dir = "");
  ~JobManager();  // stops the workers (in-flight episodes finish first)

  // Loads the store's unfinished jobs: server jobs back into the queue with their stored
  // episodes, remote runs marked failed (their client is gone). Ended jobs stay in the store
  // and are read from it when asked for: memory does not grow with the history.
  void Resume();

  // JobEngine (server/jobs/job_engine.h):
  grpc::Status Submit(const std::string& owner, const std::string& quota_key,
                      const proto::JobSpec& spec, proto::JobInfo* out,
                      const proto::JobInfo* tag = nullptr) override;
  grpc::Status CreateRemote(const std::string& owner, const std::string& quota_key,
                            const proto::JobSpec& spec, std::shared_ptr<Job>* out,
                            const proto::JobInfo* tag = nullptr) override;
  // Where a job with episodes to start stands: its place among the queued jobs (1: next; 0 once
  // running) and how many jobs share the workers round-robin, and the seconds since its first
  // episode started (0 before); false when it has none to start.
  bool QueuePlace(const std::string& id, int* position, int* sharing, double* running_s);
  // Episodes finished per second over the server's last finished episodes (0: none measured).
  double EpisodeRate();
  // How many jobs have ended since the server started: what a cache of finished jobs' figures
  // (the leaderboard's standings) is valid for.
  uint64_t EndedCount() const { return ended_count_.load(); }
  grpc::Status AcquireRemoteSlot(const std::string& quota_key) override;
  void ReleaseRemoteSlot(const std::string& quota_key) override;
  grpc::Status FinishRemoteEpisode(const std::shared_ptr<Job>& job, int index,
                                   const EpisodeRecord& record) override;
  void EndRemote(const std::shared_ptr<Job>& job, proto::JobState state,
                 const std::string& error) override;
  bool IsCancelled(const std::shared_ptr<Job>& job) override;
  // Workers outside the server (gnbench-worker over the Workers service,
  // server/service/worker_service.h) lease episodes from the same queue as the server's own
  // threads. A lease lasts `lease_s` unless renewed; an expired one goes back to the queue, first
  // in line, and its late result is dropped.
  void ConfigureLeases(double lease_s, std::string models_digest);
  grpc::Status Lease(const std::string& worker, const std::string& holder,
                     std::chrono::milliseconds wait, proto::EpisodeLease* out) override;
  bool WaitForWork(std::chrono::milliseconds timeout) override;
  grpc::Status Renew(const std::string& lease, const std::string& holder) override;
  grpc::Status Complete(const std::string& lease, const std::string& holder,
                        const proto::EpisodeResult& result, const std::string& error) override;
  // Called when the server begins to stop (SIGTERM): remote runs cut by it are recorded as such.
  void BeginShutdown();
  grpc::Status StorageStatus() override;
  grpc::Status Cancel(const std::string& caller, bool check_owner, const std::string& id,
                      proto::JobInfo* out) override;
  std::vector<proto::JobInfo> List(const std::string& owner) override;
  grpc::Status Report(const std::string& id, std::shared_ptr<const proto::JobReport>* out) override;
  grpc::Status StoredEpisodes(const std::string& id,
                              std::vector<proto::EpisodeResult>* out) override;
  grpc::Status Find(const std::string& id, std::shared_ptr<Job>* out,
                    bool episodes = false) override;
  bool WaitEvents(const std::shared_ptr<Job>& job, size_t* cursor,
                  std::vector<proto::JobEvent>* events, std::chrono::milliseconds timeout) override;
  proto::JobEvent Snapshot(const std::shared_ptr<Job>& job) override;

 private:
  grpc::Status Admit(const std::string& owner, const std::string& quota_key,
                     const proto::JobSpec& spec, bool remote, const proto::JobInfo* tag,
                     std::shared_ptr<Job>* out);
  void WorkerLoop(int worker);
  // With mu_ held and work to start: the next episode, round robin over the queued jobs.
  void TakeLocked(std::shared_ptr<Job>* job, int* index, const std::string& where);
  // With mu_ held: an episode that was started comes back unfinished (first in line).
  void RequeueLocked(const std::shared_ptr<Job>& job, int index);
  void SetRunningLocked(const std::shared_ptr<Job>& job, int index, const std::string& where);
  void ExpireLeasesLocked();
  // A worker's record against its leased episode (result_check.h): "" or what is wrong.
  std::string CheckResultLocked(const Job& job, int index,
                                const proto::EpisodeResult& result) const;
  // Commits a finished episode before anyone is told of it; a job that has ended (cancelled)
  // keeps no more. Throws StoreError.
  void SaveUnlessEnded(const std::shared_ptr<Job>& job, const proto::EpisodeResult& result);
  // With mu_ held: records a finished episode, ends the job when it was the last.
  void Finish(const std::shared_ptr<Job>& job, int index, proto::EpisodeResult result);
  void End(const std::shared_ptr<Job>& job, proto::JobState state, const std::string& error);
  proto::JobEvent EventLocked(const Job& job) const;
  // With mu_ held: a store write failed. The queue pauses (each active job says why) until the
  // watcher's probe write succeeds; a lost database stops work for good.
  void StorageFaultLocked(const StoreError& e);
  grpc::Status StorageStatusLocked() const;
  void StorageWatcher();
  // Stores the job's state; false when the store refused it (kept for the watcher to retry).
  bool SaveStateLocked(const std::shared_ptr<Job>& job);

  const AreaRegistry& areas_;
  const AgentRegistry& agents_;
  JobStore& store_;
  const ServerLimits limits_;
  Log log_;
  const std::string weights_dir_;
  std::atomic<uint64_t> ended_count_{0};
  std::mutex mu_;
  std::condition_variable work_cv_, event_cv_;
  std::vector<std::shared_ptr<Job>> jobs_;  // the queued and running jobs, oldest first
  // The reports last built, most recent first (at most kCachedReports).
  static constexpr size_t kCachedReports = 8;
  std::list<std::pair<std::string, std::shared_ptr<const proto::JobReport>>> reports_;
  void CacheReportLocked(const std::string& id, std::shared_ptr<const proto::JobReport> r);
  std::vector<std::shared_ptr<Job>> queue_;  // server jobs with episodes to start, oldest first
  std::deque<std::chrono::steady_clock::time_point> finish_times_;  // the last episodes' ends
  size_t next_job_ = 0;  // round-robin position in queue_
  bool stopping_ = false;
  bool shutting_down_ = false;
  bool trim_memory_ = false;                  // a job ended since the storage watcher's last tick
  int remote_open_ = 0;                       // remote-run streams holding a slot
  std::map<std::string, int> remote_by_key_;  // of them, by quota key
  std::string storage_fault_;                 // empty while writes succeed
  bool storage_lost_ = false;
  std::vector<std::shared_ptr<Job>> unsaved_states_;  // job states to store when space returns
  std::condition_variable storage_cv_;
  struct LeaseEntry {
    std::shared_ptr<Job> job;
    int index = 0;
    std::string worker;
    std::string holder;  // the worker token's name
    std::chrono::steady_clock::time_point deadline;
  };
  std::map<std::string, LeaseEntry> leases_;
  std::chrono::milliseconds lease_time_{60000};
  std::string models_digest_;
  uint64_t lease_serial_ = 0;
  std::string lease_prefix_;  // random per server start: no lease id outlives its server
  std::vector<std::thread> workers_;
  std::thread storage_watcher_;
};

}  // namespace gnbench
