// JobManager: outside workers' leases (server/jobs/job_manager.h).
#include <algorithm>
#include <chrono>
#include <map>
#include <random>

#include "server/eval/executor.h"
#include "server/jobs/episode_codec.h"
#include "server/jobs/job_manager.h"
#include "server/jobs/quote.h"
#include "server/jobs/result_check.h"

namespace gnbench {

void JobManager::ConfigureLeases(double lease_s, std::string models_digest) {
  std::lock_guard<std::mutex> lock(mu_);
  lease_time_ = std::chrono::milliseconds(std::max<long>(100, std::lround(lease_s * 1000)));
  models_digest_ = std::move(models_digest);
  std::random_device rd;
  char b[32];
  std::snprintf(b, sizeof b, "%08x%08x", rd(), rd());
  lease_prefix_ = b;
}

grpc::Status JobManager::Lease(const std::string& worker, const std::string& holder,
                               std::chrono::milliseconds wait, proto::EpisodeLease* out) {
  std::unique_lock<std::mutex> lock(mu_);
  ExpireLeasesLocked();
  work_cv_.wait_for(lock, wait,
                    [&] { return stopping_ || (!queue_.empty() && storage_fault_.empty()); });
  if (stopping_ || shutting_down_)
    return {grpc::StatusCode::UNAVAILABLE, "lease: the server is stopping"};
  if (queue_.empty() || !storage_fault_.empty()) return grpc::Status::OK;  // nothing yet
  std::shared_ptr<Job> job;
  int index = -1;
  TakeLocked(&job, &index, worker);
  const std::string id = lease_prefix_ + "-" + std::to_string(++lease_serial_);
  leases_[id] = {job, index, worker, holder, std::chrono::steady_clock::now() + lease_time_};
  out->set_lease(id);
  out->set_job(job->info.id());
  out->set_index(index);
  *out->mutable_spec() = job->info.spec();
  out->set_weights(job->info.weights());
  out->set_models_digest(models_digest_);
  out->set_lease_s(std::chrono::duration<double>(lease_time_).count());
  // The rest outside mu_: a job's tasks do not change once admitted, and an area's digest
  // (hashing its bundle files) is computed on its first lease.
  lock.unlock();
  int t = 0;
  const AreaTasks& at = job->AreaOf(index, &t);
  out->set_area(at.area->name);
  out->set_area_digest(areas_.Digest(at.area->name));
  out->set_task_json(TasksToJson({at.tasks[t]}));
  out->set_seed(EpisodeSeed(out->spec().seed(), at.tasks[t].id));
  return grpc::Status::OK;
}

bool JobManager::WaitForWork(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mu_);
  return work_cv_.wait_for(lock, timeout, [&] {
    return stopping_ || shutting_down_ || (!queue_.empty() && storage_fault_.empty());
  });
}

// A lease taken by another worker token.
static grpc::Status NotTheHolder(const std::string& call, const std::string& lease) {
  return {grpc::StatusCode::PERMISSION_DENIED,
          call + ": lease " + Quote(lease) + " is held by another worker token"};
}

grpc::Status JobManager::Renew(const std::string& lease, const std::string& holder) {
  std::lock_guard<std::mutex> lock(mu_);
  ExpireLeasesLocked();
  auto it = leases_.find(lease);
  if (it == leases_.end())
    return {grpc::StatusCode::NOT_FOUND, "lease: " + Quote(lease) + " has expired or ended"};
  if (it->second.holder != holder) return NotTheHolder("renew", lease);
  it->second.deadline = std::chrono::steady_clock::now() + lease_time_;
  return grpc::Status::OK;
}

std::string JobManager::CheckResultLocked(const Job& job, int index,
                                          const proto::EpisodeResult& result) const {
  int t = 0;
  const AreaTasks& at = job.AreaOf(index, &t);
  return CheckLeasedResult(result, index, *at.area, at.tasks[t], EpisodeOptionsOf(job.info.spec()));
}

void JobManager::ExpireLeasesLocked() {
  const auto now = std::chrono::steady_clock::now();
  for (auto it = leases_.begin(); it != leases_.end();) {
    if (it->second.deadline > now) {
      ++it;
      continue;
    }
    const LeaseEntry& e = it->second;
    e.job->in_flight--;
    SetRunningLocked(e.job, e.index, "");
    log_("job " + e.job->info.id() + ": episode " + std::to_string(e.index) + " on " + e.worker +
         ": lease expired; it runs again");
    if (JobActive(e.job->info.state())) RequeueLocked(e.job, e.index);
    it = leases_.erase(it);
  }
}

grpc::Status JobManager::Complete(const std::string& lease, const std::string& holder,
                                  const proto::EpisodeResult& result, const std::string& error) {
  std::shared_ptr<Job> job;
  int index = -1;
  std::string worker;
  {
    std::lock_guard<std::mutex> lock(mu_);
    ExpireLeasesLocked();
    auto it = leases_.find(lease);
    if (it == leases_.end()) {
      log_("lease " + lease + ": a late result (episode " + std::to_string(result.index()) +
           "), dropped: the lease expired or its job ended");
      return {grpc::StatusCode::ABORTED,
              "lease: " + Quote(lease) + " has expired or its job ended; the result is dropped"};
    }
    if (it->second.holder != holder) return NotTheHolder("complete", lease);
    job = it->second.job;
    index = it->second.index;
    worker = it->second.worker;
    leases_.erase(it);
    job->in_flight--;
    SetRunningLocked(job, index, "");
    if (!JobActive(job->info.state())) return grpc::Status::OK;
    const std::string wrong = error.empty() ? CheckResultLocked(*job, index, result) : "";
    if (!error.empty() || !wrong.empty()) {
      RequeueLocked(job, index);
      const std::string why = error.empty() ? wrong : error;
      log_("job " + job->info.id() + ": episode " + std::to_string(index) + " on " + worker +
           " did not run: " + why + "; it runs again");
      return error.empty() ? grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "complete: " + why)
                           : grpc::Status::OK;
    }
  }
  try {
    DecodeEpisode(result);  // a record the report can be built from, else it runs again
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(mu_);
    if (JobActive(job->info.state())) RequeueLocked(job, index);
    return {grpc::StatusCode::INVALID_ARGUMENT, std::string("complete: result: ") + e.what()};
  }
  std::optional<StoreError> fault;
  try {
    SaveUnlessEnded(job, result);
  } catch (const StoreError& e) {
    fault.emplace(e);
  }
  std::lock_guard<std::mutex> lock(mu_);
  if (!JobActive(job->info.state())) return grpc::Status::OK;
  if (fault) {
    RequeueLocked(job, index);
    StorageFaultLocked(*fault);
    return grpc::Status::OK;  // not the worker's fault: the episode waits for the store
  }
  Finish(job, index, result);
  return grpc::Status::OK;
}

}  // namespace gnbench
