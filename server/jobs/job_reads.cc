// JobManager: finding, cancelling, listing, reporting and watching jobs.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <map>

#include "server/jobs/episode_codec.h"
#include "server/jobs/job_manager.h"
#include "server/jobs/job_report.h"
#include "server/jobs/quote.h"

namespace gnbench {

void JobManager::CacheReportLocked(const std::string& id,
                                   std::shared_ptr<const proto::JobReport> r) {
  std::erase_if(reports_, [&](const auto& e) { return e.first == id; });
  reports_.emplace_front(id, std::move(r));
  if (reports_.size() > kCachedReports) reports_.pop_back();
}

grpc::Status JobManager::Find(const std::string& id, std::shared_ptr<Job>* out, bool episodes) {
  // Job ids are letters, digits and '-': anything else (a NUL the store would stop at) is no job.
  const bool plain = std::all_of(id.begin(), id.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '-' || c == '_';
  });
  if (!plain || id.empty() || id.size() > 100)
    return {grpc::StatusCode::NOT_FOUND, "job: unknown job " + Quote(id)};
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
  if (!JobActive(job->info.state())) {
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
    if (JobActive(info.state())) info = it->second;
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
    return stopping_ || job->finished.size() > *cursor || !JobActive(job->info.state());
  });
  const proto::JobEvent now = EventLocked(*job);
  for (; *cursor < job->finished.size(); ++*cursor) {
    proto::JobEvent e = now;
    const int done = static_cast<int>(*cursor) + 1, successes = job->successes_after[*cursor];
    e.mutable_job()->set_done(done);
    e.mutable_job()->set_successes(successes);
    e.set_running_success_rate(static_cast<double>(successes) / done);
    if (*cursor + 1 < job->finished.size() || JobActive(job->info.state()))
      e.mutable_job()->set_state(proto::JOB_RUNNING);
    *e.mutable_episode() = job->finished[*cursor];
    events->push_back(std::move(e));
  }
  const bool ended = !JobActive(job->info.state()) || stopping_;
  if (ended) events->push_back(now);
  return ended;
}

}  // namespace gnbench

namespace gnbench {

grpc::Status JobManager::StoredEpisodes(const std::string& id,
                                        std::vector<proto::EpisodeResult>* out) {
  std::shared_ptr<Job> job;
  if (grpc::Status s = Find(id, &job); !s.ok()) return s;
  const proto::JobInfo info = Snapshot(job).job();
  if (info.state() != proto::JOB_DONE) {
    return {grpc::StatusCode::FAILED_PRECONDITION, "job: " + id + " has not finished (" +
                                                       std::to_string(info.done()) + "/" +
                                                       std::to_string(info.total()) + " episodes)"};
  }
  try {
    *out = store_.LoadEpisodes(id);
  } catch (const StoreError& e) {
    return {grpc::StatusCode::UNAVAILABLE, e.what()};
  }
  std::sort(out->begin(), out->end(),
            [](const auto& a, const auto& b) { return a.index() < b.index(); });
  return grpc::Status::OK;
}

}  // namespace gnbench
