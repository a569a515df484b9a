// JobManager: remote runs' slots and episodes.
#include <algorithm>
#include <chrono>
#include <map>

#include "server/jobs/episode_codec.h"
#include "server/jobs/job_manager.h"
#include "server/jobs/quote.h"

namespace gnbench {

grpc::Status JobManager::AcquireRemoteSlot(const std::string& quota_key) {
  std::lock_guard<std::mutex> lock(mu_);
  if (remote_open_ >= limits_.max_remote_runs) {
    return {grpc::StatusCode::RESOURCE_EXHAUSTED,
            "remote runs: " + std::to_string(remote_open_) +
                " starting or running, the server's limit is " +
                std::to_string(limits_.max_remote_runs) + " (--max-remote-runs)"};
  }
  int& mine = remote_by_key_[quota_key];
  if (mine >= limits_.max_remote_runs_per_owner) {
    return {grpc::StatusCode::RESOURCE_EXHAUSTED,
            "remote runs: " + quota_key + " has " + std::to_string(mine) +
                " starting or running, the limit is " +
                std::to_string(limits_.max_remote_runs_per_owner) +
                " (--max-remote-runs-per-owner)"};
  }
  ++mine;
  ++remote_open_;
  return grpc::Status::OK;
}

void JobManager::ReleaseRemoteSlot(const std::string& quota_key) {
  std::lock_guard<std::mutex> lock(mu_);
  --remote_open_;
  if (--remote_by_key_[quota_key] <= 0) remote_by_key_.erase(quota_key);
}

grpc::Status JobManager::FinishRemoteEpisode(const std::shared_ptr<Job>& job, int index,
                                             const EpisodeRecord& record) {
  proto::EpisodeResult result = EncodeEpisode(record, index);
  try {
    store_.SaveEpisode(job->info.id(), result);
  } catch (const StoreError& e) {
    std::lock_guard<std::mutex> lock(mu_);
    StorageFaultLocked(e);
    const grpc::Status s = StorageStatusLocked();
    if (JobActive(job->info.state())) {
      End(job, proto::JOB_FAILED,
          "episode " + std::to_string(index) + " could not be stored: " + s.error_message() + "; " +
              std::to_string(job->info.done()) + " of " + std::to_string(job->info.total()) +
              " episodes stored");
    }
    return s;
  }
  std::lock_guard<std::mutex> lock(mu_);
  if (JobActive(job->info.state())) Finish(job, index, std::move(result));
  return grpc::Status::OK;
}

void JobManager::EndRemote(const std::shared_ptr<Job>& job, proto::JobState state,
                           const std::string& error) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!JobActive(job->info.state())) return;
  if (shutting_down_) {
    End(job, proto::JOB_FAILED,
        "the server stopped (SIGTERM) during this remote run: " + std::to_string(job->info.done()) +
            " of " + std::to_string(job->info.total()) + " episodes stored");
    return;
  }
  End(job, state, error);
}

bool JobManager::IsCancelled(const std::shared_ptr<Job>& job) {
  std::lock_guard<std::mutex> lock(mu_);
  return !JobActive(job->info.state());
}

}  // namespace gnbench
