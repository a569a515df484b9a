// JobManager: the queue, admission and the server's own worker threads. Its other parts:
// job_storage.cc (storage faults), job_leases.cc (outside workers), job_remote.cc (remote runs),
// job_reads.cc (find, cancel, list, report, watch).
#include "server/jobs/job_manager.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <map>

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
  for (const auto& j : jobs_) active += j->quota_key == quota_key && JobActive(j->info.state());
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
    if (!JobActive(job->info.state())) continue;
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

void JobManager::SaveUnlessEnded(const std::shared_ptr<Job>& job,
                                 const proto::EpisodeResult& result) {
  bool ended;
  {
    std::lock_guard<std::mutex> lock(mu_);
    ended = !JobActive(job->info.state());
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

}  // namespace gnbench
