// JobManager: storage faults, the watcher that retries them, and the start of a shutdown.
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <map>

#include "server/jobs/episode_codec.h"
#include "server/jobs/job_manager.h"
#include "server/jobs/quote.h"

namespace gnbench {

void JobManager::StorageFaultLocked(const StoreError& e) {
  const bool fresh = storage_fault_.empty();
  storage_fault_ = e.what();
  storage_lost_ = storage_lost_ || e.kind == StoreError::kLost;
  if (fresh || e.kind == StoreError::kLost) {
    log_("storage: " + storage_fault_ +
         (storage_lost_ ? "; work stopped" : "; work paused until writes succeed again"));
  }
  for (const auto& j : jobs_) {
    if (JobActive(j->info.state()) && !j->info.remote())
      j->info.set_error("paused: " + storage_fault_);
  }
  event_cv_.notify_all();
  storage_cv_.notify_all();
}

grpc::Status JobManager::StorageStatusLocked() const {
  if (storage_fault_.empty()) return grpc::Status::OK;
  if (storage_lost_) return {grpc::StatusCode::UNAVAILABLE, storage_fault_};
  return {grpc::StatusCode::RESOURCE_EXHAUSTED,
          storage_fault_ + " (nothing stored is lost; work resumes when writes succeed again)"};
}

grpc::Status JobManager::StorageStatus() {
  std::lock_guard<std::mutex> lock(mu_);
  return StorageStatusLocked();
}

bool JobManager::SaveStateLocked(const std::shared_ptr<Job>& job) {
  try {
    store_.SetState(job->info);
    return true;
  } catch (const StoreError& e) {
    if (std::find(unsaved_states_.begin(), unsaved_states_.end(), job) == unsaved_states_.end())
      unsaved_states_.push_back(job);
    StorageFaultLocked(e);
    return false;
  }
}

void JobManager::StorageWatcher() {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    storage_cv_.wait_for(
        lock, std::min<std::chrono::milliseconds>(std::chrono::seconds(1), lease_time_ / 4),
        [&] { return stopping_; });
    if (stopping_) return;
    ExpireLeasesLocked();
    if (trim_memory_) {  // a job has ended: give the heap its freed pages back
      trim_memory_ = false;
      malloc_trim(0);
    }
    if (storage_fault_.empty() || storage_lost_) continue;
    lock.unlock();
    bool ok = true;
    try {
      store_.Probe();
    } catch (const StoreError& e) {
      ok = false;
      lock.lock();
      if (e.kind == StoreError::kLost) StorageFaultLocked(e);
      continue;
    }
    lock.lock();
    if (!ok) continue;
    std::vector<std::shared_ptr<Job>> unsaved;
    unsaved.swap(unsaved_states_);
    try {
      for (size_t i = 0; i < unsaved.size(); ++i) {
        store_.SetState(unsaved[i]->info);
        if (!JobActive(unsaved[i]->info.state())) std::erase(jobs_, unsaved[i]);
        unsaved[i] = nullptr;
      }
    } catch (const StoreError& e) {
      for (auto& j : unsaved)
        if (j) unsaved_states_.push_back(j);
      StorageFaultLocked(e);
      continue;
    }
    log_("storage: writes succeed again; work resumes");
    storage_fault_.clear();
    for (const auto& j : jobs_) {
      if (JobActive(j->info.state()) && j->info.error().rfind("paused: ", 0) == 0)
        j->info.clear_error();
    }
    work_cv_.notify_all();
    event_cv_.notify_all();
  }
}

void JobManager::BeginShutdown() {
  std::lock_guard<std::mutex> lock(mu_);
  shutting_down_ = true;
}

}  // namespace gnbench
