#include "server/jobs/job_manager.h"

#include <malloc.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <map>
#include <random>

#include "server/eval/executor.h"
#include "server/eval/task.h"
#include "server/jobs/episode_codec.h"
#include "server/jobs/job_report.h"
#include "server/jobs/quote.h"

namespace gnbench {
namespace {

std::string Percent(int num, int den) {
  if (den == 0) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.1f%%", 100.0 * num / den);
  return b;
}

std::string Describe(const proto::JobSpec& spec, const ExpandedJob& e) {
  std::string areas;
  for (const auto& a : spec.areas()) areas += (areas.empty() ? "" : ",") + a;
  std::string specs;
  for (const AreaTasks& at : e.areas) {
    if (specs.find(at.task_spec) == std::string::npos)
      specs += (specs.empty() ? "" : "+") + at.task_spec;
  }
  return spec.agent() + " on " + areas + ", " + specs + " tasks, seed " +
         std::to_string(spec.seed()) + ", " + std::to_string(e.total) + " episodes";
}

bool Active(proto::JobState s) { return s == proto::JOB_QUEUED || s == proto::JOB_RUNNING; }

}  // namespace

const AreaTasks& Job::AreaOf(int index, int* task_index) const {
  for (const AreaTasks& at : expanded.areas) {
    if (index < static_cast<int>(at.tasks.size())) {
      *task_index = index;
      return at;
    }
    index -= static_cast<int>(at.tasks.size());
  }
  throw std::out_of_range("episode index beyond the job");
}

JobManager::JobManager(const AreaRegistry& areas, const AgentRegistry& agents, JobStore& store,
                       const ServerLimits& limits, int workers, Log log, std::string weights_dir)
    : areas_(areas),
      agents_(agents),
      store_(store),
      limits_(limits),
      log_(std::move(log)),
      weights_dir_(std::move(weights_dir)) {
  for (int i = 0; i < workers; ++i) workers_.emplace_back([this, i] { WorkerLoop(i); });
  storage_watcher_ = std::thread([this] { StorageWatcher(); });
}

JobManager::~JobManager() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
  }
  work_cv_.notify_all();
  event_cv_.notify_all();
  storage_cv_.notify_all();
  for (auto& t : workers_) t.join();
  storage_watcher_.join();
}

void JobManager::StorageFaultLocked(const StoreError& e) {
  const bool fresh = storage_fault_.empty();
  storage_fault_ = e.what();
  storage_lost_ = storage_lost_ || e.kind == StoreError::kLost;
  if (fresh || e.kind == StoreError::kLost) {
    log_("storage: " + storage_fault_ +
         (storage_lost_ ? "; work stopped" : "; work paused until writes succeed again"));
  }
  for (const auto& j : jobs_) {
    if (Active(j->info.state()) && !j->info.remote())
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
        if (!Active(unsaved[i]->info.state())) std::erase(jobs_, unsaved[i]);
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
      if (Active(j->info.state()) && j->info.error().rfind("paused: ", 0) == 0)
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

void JobManager::Resume() {
  for (StoredJob& stored : store_.LoadActive()) {
    auto job = std::make_shared<Job>();
    job->info = stored.info;
    job->info.clear_running();  // whatever ran when the server stopped runs again
    job->quota_key = job->info.owner();
    if (job->info.remote()) {
      const size_t kept = stored.episodes.size();
      job->info.set_state(proto::JOB_FAILED);
      job->info.set_error("the server stopped during this remote run: " + std::to_string(kept) +
                          " of " + std::to_string(job->info.total()) + " episodes stored");
      job->info.set_done(static_cast<int>(kept));
      store_.SetState(job->info);
      log_("job " + job->info.id() + " failed: " + job->info.error());
      continue;
    }
    grpc::Status s;
    try {
      s = ExpandJob(job->info.spec(), areas_, limits_, &agents_, &job->expanded,
                    !job->info.suite().empty());
    } catch (const std::exception& e) {
      s = {grpc::StatusCode::FAILED_PRECONDITION, e.what()};
    }
    if (!s.ok() || job->expanded.total != job->info.total()) {
      job->info.set_state(proto::JOB_FAILED);
      job->info.set_error("cannot resume: " +
                          (s.ok() ? std::string("the areas' tasks changed") : s.error_message()));
      store_.SetState(job->info);
      log_("job " + job->info.id() + " failed: " + job->info.error());
      continue;
    }
    job->results.resize(job->expanded.total);
    job->info.set_done(0);
    job->info.set_successes(0);
    for (proto::EpisodeResult& r : stored.episodes) {
      if (r.index() < 0 || r.index() >= job->expanded.total || job->results[r.index()]) continue;
      job->info.set_done(job->info.done() + 1);
      job->info.set_successes(job->info.successes() + (r.outcome() == "success"));
      job->finished.push_back(WithoutTrace(r));
      job->successes_after.push_back(job->info.successes());
      job->results[r.index()] = std::move(r);
    }
    for (int i = 0; i < job->expanded.total; ++i) {
      if (!job->results[i]) job->pending.push_back(i);
    }
    log_("job " + job->info.id() + " resumed: " + std::to_string(job->info.done()) + "/" +
         std::to_string(job->info.total()) + " episodes stored");
    std::lock_guard<std::mutex> lock(mu_);
    jobs_.push_back(job);
    if (job->pending.empty()) {
      End(job, proto::JOB_DONE, "");
    } else {
      queue_.push_back(job);
    }
  }
  work_cv_.notify_all();
}

grpc::Status JobManager::Admit(const std::string& owner, const std::string& quota_key,
                               const proto::JobSpec& spec, bool remote, const proto::JobInfo* tag,
                               std::shared_ptr<Job>* out) {
  auto job = std::make_shared<Job>();
  const bool submission = tag && !tag->suite().empty();
  try {
    if (grpc::Status s = ExpandJob(spec, areas_, limits_, remote ? nullptr : &agents_,
                                   &job->expanded, submission);
        !s.ok()) {
      return s;
    }
  } catch (const std::exception& e) {
    return {grpc::StatusCode::FAILED_PRECONDITION, std::string("tasks: ") + e.what()};
  }
  std::lock_guard<std::mutex> lock(mu_);
  if (grpc::Status s = StorageStatusLocked(); !s.ok()) return s;
  int active = 0;
  for (const auto& j : jobs_) active += j->quota_key == quota_key && Active(j->info.state());
  if (active >= limits_.max_active_jobs_per_owner) {
    return {grpc::StatusCode::RESOURCE_EXHAUSTED,
            "jobs: " + quota_key + " already has " + std::to_string(active) +
                " queued or running jobs, the limit is " +
                std::to_string(limits_.max_active_jobs_per_owner)};
  }
  job->info.set_owner(owner);
  job->quota_key = quota_key;
  *job->info.mutable_spec() = spec;
  job->info.set_state(remote ? proto::JOB_RUNNING : proto::JOB_QUEUED);
  job->info.set_total(job->expanded.total);
  job->info.set_remote(remote);
  job->info.set_created_unix(static_cast<int64_t>(std::time(nullptr)));
  if (submission) {
    job->info.set_suite(tag->suite());
    job->info.set_split(tag->split());
    job->info.set_digest(tag->digest());
    *job->info.mutable_entry() = tag->entry();
    job->info.set_method(tag->method());
    job->info.set_weights(tag->weights());
  }
  try {
    job->info.set_id(store_.CreateJob(job->info));
  } catch (const StoreError& e) {
    StorageFaultLocked(e);
    return StorageStatusLocked();
  }
  job->results.resize(job->expanded.total);
  if (remote) {
    job->started = std::chrono::steady_clock::now();
  } else {
    for (int i = 0; i < job->expanded.total; ++i) job->pending.push_back(i);
  }
  jobs_.push_back(job);
  log_("job " + job->info.id() + (remote ? " remote run" : " submitted") + " by " + owner + ": " +
       Describe(spec, job->expanded));
  if (job->expanded.total == 0) {
    End(job, proto::JOB_DONE, "");
  } else if (!remote) {
    queue_.push_back(job);
    work_cv_.notify_all();
  }
  *out = job;
  return grpc::Status::OK;
}

grpc::Status JobManager::Submit(const std::string& owner, const std::string& quota_key,
                                const proto::JobSpec& spec, proto::JobInfo* out,
                                const proto::JobInfo* tag) {
  std::shared_ptr<Job> job;
  if (grpc::Status s = Admit(owner, quota_key, spec, false, tag, &job); !s.ok()) return s;
  std::lock_guard<std::mutex> lock(mu_);
  *out = job->info;
  return grpc::Status::OK;
}

grpc::Status JobManager::CreateRemote(const std::string& owner, const std::string& quota_key,
                                      const proto::JobSpec& spec, std::shared_ptr<Job>* out,
                                      const proto::JobInfo* tag) {
  return Admit(owner, quota_key, spec, true, tag, out);
}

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

void JobManager::TakeLocked(std::shared_ptr<Job>* out, int* index, const std::string& where) {
  // Round robin over the queued jobs: one episode of each in turn.
  next_job_ %= queue_.size();
  std::shared_ptr<Job> job = queue_[next_job_];
  *index = job->pending.front();
  job->pending.pop_front();
  job->in_flight++;
  if (job->pending.empty()) {
    queue_.erase(queue_.begin() + static_cast<long>(next_job_));
  } else {
    ++next_job_;
  }
  if (job->info.state() == proto::JOB_QUEUED) {
    job->info.set_state(proto::JOB_RUNNING);
    job->started = std::chrono::steady_clock::now();
    log_("job " + job->info.id() + " running");
  }
  SetRunningLocked(job, *index, where);
  *out = std::move(job);
}

void JobManager::RequeueLocked(const std::shared_ptr<Job>& job, int index) {
  job->pending.push_front(index);
  if (std::find(queue_.begin(), queue_.end(), job) == queue_.end()) queue_.push_back(job);
  work_cv_.notify_all();
}

void JobManager::SetRunningLocked(const std::shared_ptr<Job>& job, int index,
                                  const std::string& where) {
  if (where.empty()) {
    job->running.erase(index);
  } else {
    job->running[index] = where;
  }
  job->info.clear_running();
  for (const auto& [i, w] : job->running) {
    proto::Placement* p = job->info.add_running();
    p->set_index(i);
    p->set_where(w);
  }
}

void JobManager::WorkerLoop(int worker) {
  const std::string where = "local worker " + std::to_string(worker + 1);
  EpisodeExecutor executor;
  std::map<std::string, std::unique_ptr<Agent>> agents;
  for (;;) {
    std::shared_ptr<Job> job;
    int index = -1;
    {
      std::unique_lock<std::mutex> lock(mu_);
      work_cv_.wait(lock, [&] { return stopping_ || (!queue_.empty() && storage_fault_.empty()); });
      if (stopping_) return;
      TakeLocked(&job, &index, where);
    }
    proto::EpisodeResult result;
    std::string error;
    std::optional<StoreError> fault;
    try {
      int t = 0;
      const AreaTasks& at = job->AreaOf(index, &t);
      // A submission's own weights make an agent of their own (a few kept per worker).
      const std::string& weights = job->info.weights();
      const std::string key = job->info.spec().agent() + (weights.empty() ? "" : "@" + weights);
      if (!agents.count(key) && agents.size() >= 16)
        std::erase_if(agents,
                      [](const auto& kv) { return kv.first.find('@') != std::string::npos; });
      auto& agent = agents[key];
      if (!agent) {
        agent = agents_.Make(AgentSpec{job->info.spec().agent(),
                                       weights.empty() ? "" : weights_dir_ + "/" + weights});
      }
      const NavTask& task = at.tasks[t];
      const EpisodeRecord rec =
          executor.Run({at.area, areas_.Scene(at.area->name)}, task, *agent,
                       EpisodeSeed(job->info.spec().seed(), task.id), job->expanded.episode);
      result = EncodeEpisode(rec, index);
      SaveUnlessEnded(job, result);
    } catch (const StoreError& e) {
      fault.emplace(e);
    } catch (const std::exception& e) {
      error = "episode " + std::to_string(index) + ": " + e.what();
    }
    std::lock_guard<std::mutex> lock(mu_);
    job->in_flight--;
    SetRunningLocked(job, index, "");
    if (!Active(job->info.state())) continue;
    if (fault) {  // not stored: the episode waits, first in line, for the store to take it
      RequeueLocked(job, index);
      StorageFaultLocked(*fault);
      continue;
    }
    if (!error.empty()) {
      End(job, proto::JOB_FAILED, error);
      continue;
    }
    Finish(job, index, std::move(result));
  }
}

void JobManager::ConfigureLeases(double lease_s, std::string models_digest) {
  std::lock_guard<std::mutex> lock(mu_);
  lease_time_ = std::chrono::milliseconds(std::max<long>(100, std::lround(lease_s * 1000)));
  models_digest_ = std::move(models_digest);
  std::random_device rd;
  char b[32];
  std::snprintf(b, sizeof b, "%08x%08x", rd(), rd());
  lease_prefix_ = b;
}

grpc::Status JobManager::Lease(const std::string& worker, std::chrono::milliseconds wait,
                               proto::EpisodeLease* out) {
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
  leases_[id] = {job, index, worker, std::chrono::steady_clock::now() + lease_time_};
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

grpc::Status JobManager::Renew(const std::string& lease) {
  std::lock_guard<std::mutex> lock(mu_);
  ExpireLeasesLocked();
  auto it = leases_.find(lease);
  if (it == leases_.end())
    return {grpc::StatusCode::NOT_FOUND, "lease: " + Quote(lease) + " has expired or ended"};
  it->second.deadline = std::chrono::steady_clock::now() + lease_time_;
  return grpc::Status::OK;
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
    if (Active(e.job->info.state())) RequeueLocked(e.job, e.index);
    it = leases_.erase(it);
  }
}

grpc::Status JobManager::Complete(const std::string& lease, const proto::EpisodeResult& result,
                                  const std::string& error) {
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
    job = it->second.job;
    index = it->second.index;
    worker = it->second.worker;
    leases_.erase(it);
    job->in_flight--;
    SetRunningLocked(job, index, "");
    if (!Active(job->info.state())) return grpc::Status::OK;
    if (!error.empty() || result.index() != index) {
      RequeueLocked(job, index);
      const std::string why = error.empty()
                                  ? "the result is of episode " + std::to_string(result.index()) +
                                        ", not " + std::to_string(index)
                                  : error;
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
    if (Active(job->info.state())) RequeueLocked(job, index);
    return {grpc::StatusCode::INVALID_ARGUMENT, std::string("complete: result: ") + e.what()};
  }
  std::optional<StoreError> fault;
  try {
    SaveUnlessEnded(job, result);
  } catch (const StoreError& e) {
    fault.emplace(e);
  }
  std::lock_guard<std::mutex> lock(mu_);
  if (!Active(job->info.state())) return grpc::Status::OK;
  if (fault) {
    RequeueLocked(job, index);
    StorageFaultLocked(*fault);
    return grpc::Status::OK;  // not the worker's fault: the episode waits for the store
  }
  Finish(job, index, result);
  return grpc::Status::OK;
}

void JobManager::SaveUnlessEnded(const std::shared_ptr<Job>& job,
                                 const proto::EpisodeResult& result) {
  bool ended;
  {
    std::lock_guard<std::mutex> lock(mu_);
    ended = !Active(job->info.state());
  }
  if (!ended) store_.SaveEpisode(job->info.id(), result);
}

void JobManager::Finish(const std::shared_ptr<Job>& job, int index, proto::EpisodeResult result) {
  job->info.set_done(job->info.done() + 1);
  job->info.set_successes(job->info.successes() + (result.outcome() == "success"));
  job->finished.push_back(WithoutTrace(result));
  job->successes_after.push_back(job->info.successes());
  job->results[index] = std::move(result);
  if (!job->info.remote()) {
    finish_times_.push_back(std::chrono::steady_clock::now());
    if (finish_times_.size() > 64) finish_times_.pop_front();
  }
  if (job->info.done() == job->info.total()) End(job, proto::JOB_DONE, "");
  event_cv_.notify_all();
}

bool JobManager::QueuePlace(const std::string& id, int* position, int* sharing, double* running_s) {
  std::lock_guard<std::mutex> lock(mu_);
  *position = 0;
  *running_s = 0;
  *sharing = static_cast<int>(queue_.size());
  int queued = 0;
  for (const auto& j : queue_) {
    queued += j->info.state() == proto::JOB_QUEUED;
    if (j->info.id() == id) {
      if (j->info.state() == proto::JOB_QUEUED) *position = queued;
      if (j->started) {
        *running_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - *j->started).count();
      }
      return true;
    }
  }
  return false;
}

double JobManager::EpisodeRate() {
  std::lock_guard<std::mutex> lock(mu_);
  if (finish_times_.size() < 2) return 0;
  const double s =
      std::chrono::duration<double>(finish_times_.back() - finish_times_.front()).count();
  return s > 0 ? static_cast<double>(finish_times_.size() - 1) / s : 0;
}

void JobManager::End(const std::shared_ptr<Job>& job, proto::JobState state,
                     const std::string& error) {
  if (state == proto::JOB_DONE) {
    std::vector<proto::EpisodeResult> episodes;
    for (auto& r : job->results) episodes.push_back(std::move(*r));
    job->info.set_state(state);
    job->report = std::make_shared<const proto::JobReport>(
        BuildJobReport(job->info, job->expanded, episodes));
    CacheReportLocked(job->info.id(), job->report);
  }
  job->results.clear();
  job->results.shrink_to_fit();
  job->running.clear();
  job->info.clear_running();
  std::erase_if(leases_, [&](const auto& kv) { return kv.second.job == job; });
  ++ended_count_;
  job->info.set_state(state);
  job->info.set_error(error);
  job->pending.clear();
  std::erase(queue_, job);
  // Out of memory once its end is stored (else when the watcher has stored it): whoever still
  // holds the job (a watcher, a worker finishing an episode of a cancelled job, a remote run)
  // keeps it alive until it lets go; later calls read the store.
  if (SaveStateLocked(job)) std::erase(jobs_, job);
  trim_memory_ = true;
  if (state == proto::JOB_DONE) {
    log_("job " + job->info.id() + " done: success " +
         Percent(job->info.successes(), job->info.total()) + " (" +
         std::to_string(job->info.successes()) + "/" + std::to_string(job->info.total()) + ")");
  } else {
    log_("job " + job->info.id() + (state == proto::JOB_CANCELLED ? " cancelled: " : " failed: ") +
         error);
  }
  event_cv_.notify_all();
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
    if (Active(job->info.state())) {
      End(job, proto::JOB_FAILED,
          "episode " + std::to_string(index) + " could not be stored: " + s.error_message() + "; " +
              std::to_string(job->info.done()) + " of " + std::to_string(job->info.total()) +
              " episodes stored");
    }
    return s;
  }
  std::lock_guard<std::mutex> lock(mu_);
  if (Active(job->info.state())) Finish(job, index, std::move(result));
  return grpc::Status::OK;
}

void JobManager::EndRemote(const std::shared_ptr<Job>& job, proto::JobState state,
                           const std::string& error) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!Active(job->info.state())) return;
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
  return !Active(job->info.state());
}

void JobManager::CacheReportLocked(const std::string& id,
                                   std::shared_ptr<const proto::JobReport> r) {
  std::erase_if(reports_, [&](const auto& e) { return e.first == id; });
  reports_.emplace_front(id, std::move(r));
  if (reports_.size() > kCachedReports) reports_.pop_back();
}

grpc::Status JobManager::Find(const std::string& id, std::shared_ptr<Job>* out, bool episodes) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    for (const auto& j : jobs_) {
      if (j->info.id() == id) {
        *out = j;
        return grpc::Status::OK;
      }
    }
  }
  // An ended job: from the store, for as long as the caller holds it.
  try {
    std::optional<proto::JobInfo> info = store_.LoadJob(id);
    if (!info) return {grpc::StatusCode::NOT_FOUND, "job: unknown job " + Quote(id)};
    auto job = std::make_shared<Job>();
    job->info = std::move(*info);
    if (episodes) {
      int successes = 0;
      for (proto::EpisodeResult& r : store_.LoadEpisodes(id)) {
        successes += r.outcome() == "success";
        job->finished.push_back(WithoutTrace(r));
        job->successes_after.push_back(successes);
      }
    }
    *out = job;
    return grpc::Status::OK;
  } catch (const StoreError& e) {
    return {e.kind == StoreError::kCorrupt ? grpc::StatusCode::DATA_LOSS
                                           : grpc::StatusCode::UNAVAILABLE,
            e.what()};
  }
}

grpc::Status JobManager::Cancel(const std::string& caller, bool check_owner, const std::string& id,
                                proto::JobInfo* out) {
  std::shared_ptr<Job> job;
  if (grpc::Status s = Find(id, &job); !s.ok()) return s;
  std::lock_guard<std::mutex> lock(mu_);
  if (check_owner && job->info.owner() != caller) {
    return {grpc::StatusCode::PERMISSION_DENIED,
            "job: " + id + " belongs to " + job->info.owner() + ", not " + caller};
  }
  if (!Active(job->info.state())) {
    return {grpc::StatusCode::FAILED_PRECONDITION,
            "job: " + id + " has already ended (" + proto::JobState_Name(job->info.state()) + ")"};
  }
  End(job, proto::JOB_CANCELLED, "cancelled by " + caller);
  *out = job->info;
  return grpc::Status::OK;
}

std::vector<proto::JobInfo> JobManager::List(const std::string& owner) {
  // The store's records, newest first, with the live counts of the jobs in memory. The live ones
  // are copied first: a job that ends in between is then newer in the store, whose record wins.
  std::map<std::string, proto::JobInfo> live;
  std::vector<proto::JobInfo> fresh;  // live jobs the store's list does not have yet
  {
    std::lock_guard<std::mutex> lock(mu_);
    for (auto it = jobs_.rbegin(); it != jobs_.rend(); ++it) {
      if (owner.empty() || (*it)->info.owner() == owner) live[(*it)->info.id()] = (*it)->info;
    }
  }
  std::vector<proto::JobInfo> out;
  try {
    out = store_.ListJobs(owner);
  } catch (const StoreError&) {
    out.clear();  // an unreadable store: at least the jobs in memory
  }
  for (proto::JobInfo& info : out) {
    auto it = live.find(info.id());
    if (it == live.end()) continue;
    if (Active(info.state())) info = it->second;
    live.erase(it);
  }
  for (auto& [id, info] : live) fresh.push_back(std::move(info));
  std::sort(fresh.begin(), fresh.end(),
            [](const proto::JobInfo& a, const proto::JobInfo& b) { return a.id() > b.id(); });
  out.insert(out.begin(), fresh.begin(), fresh.end());
  return out;
}

grpc::Status JobManager::Report(const std::string& id,
                                std::shared_ptr<const proto::JobReport>* out) {
  std::shared_ptr<Job> job;
  if (grpc::Status s = Find(id, &job); !s.ok()) return s;
  proto::JobInfo info;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (job->report) {
      *out = job->report;
      return grpc::Status::OK;
    }
    for (const auto& [rid, r] : reports_) {
      if (rid == id) {
        *out = r;
        return grpc::Status::OK;
      }
    }
    info = job->info;
  }
  if (info.state() != proto::JOB_DONE) {
    return {grpc::StatusCode::FAILED_PRECONDITION,
            "job: " + id + " is " + proto::JobState_Name(info.state()) + " (" +
                std::to_string(info.done()) + "/" + std::to_string(info.total()) + " episodes)" +
                (info.error().empty() ? "" : ": " + info.error())};
  }
  // A job that finished before this server started: its report is built from the store.
  ExpandedJob expanded;
  grpc::Status s;
  try {
    s = ExpandJob(info.spec(), areas_, limits_, info.remote() ? nullptr : &agents_, &expanded,
                  !info.suite().empty());
  } catch (const std::exception& e) {
    s = {grpc::StatusCode::FAILED_PRECONDITION, e.what()};
  }
  if (!s.ok())
    return {grpc::StatusCode::FAILED_PRECONDITION, "job: " + id + ": " + s.error_message()};
  std::vector<proto::EpisodeResult> episodes;
  try {
    episodes = store_.LoadEpisodes(id);
  } catch (const StoreError& e) {
    return {e.kind == StoreError::kCorrupt ? grpc::StatusCode::DATA_LOSS
                                           : grpc::StatusCode::UNAVAILABLE,
            e.what()};
  }
  if (static_cast<int>(episodes.size()) != expanded.total) {
    return {grpc::StatusCode::DATA_LOSS, "job: " + id + ": " + std::to_string(episodes.size()) +
                                             " of " + std::to_string(expanded.total) +
                                             " episodes stored"};
  }
  std::shared_ptr<const proto::JobReport> report;
  try {
    report = std::make_shared<const proto::JobReport>(BuildJobReport(info, expanded, episodes));
  } catch (const std::exception& e) {  // a record that parses but does not decode
    return {grpc::StatusCode::DATA_LOSS, "job " + id + ": a stored episode cannot be decoded (" +
                                             e.what() + ") in --db " + store_.path()};
  }
  std::lock_guard<std::mutex> lock(mu_);
  CacheReportLocked(id, report);
  *out = report;
  return grpc::Status::OK;
}

proto::JobEvent JobManager::EventLocked(const Job& job) const {
  proto::JobEvent e;
  *e.mutable_job() = job.info;
  e.set_running_success_rate(
      job.info.done() ? static_cast<double>(job.info.successes()) / job.info.done() : 0.0);
  if (job.started)
    e.set_elapsed_s(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - *job.started).count());
  return e;
}

proto::JobEvent JobManager::Snapshot(const std::shared_ptr<Job>& job) {
  std::lock_guard<std::mutex> lock(mu_);
  return EventLocked(*job);
}

bool JobManager::WaitEvents(const std::shared_ptr<Job>& job, size_t* cursor,
                            std::vector<proto::JobEvent>* events,
                            std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mu_);
  event_cv_.wait_for(lock, timeout, [&] {
    return stopping_ || job->finished.size() > *cursor || !Active(job->info.state());
  });
  const proto::JobEvent now = EventLocked(*job);
  for (; *cursor < job->finished.size(); ++*cursor) {
    proto::JobEvent e = now;
    const int done = static_cast<int>(*cursor) + 1, successes = job->successes_after[*cursor];
    e.mutable_job()->set_done(done);
    e.mutable_job()->set_successes(successes);
    e.set_running_success_rate(static_cast<double>(successes) / done);
    if (*cursor + 1 < job->finished.size() || Active(job->info.state()))
      e.mutable_job()->set_state(proto::JOB_RUNNING);
    *e.mutable_episode() = job->finished[*cursor];
    events->push_back(std::move(e));
  }
  const bool ended = !Active(job->info.state()) || stopping_;
  if (ended) events->push_back(now);
  return ended;
}

}  // namespace gnbench
