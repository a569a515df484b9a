// Submissions: a submission's status, score, listing, standings and pictures.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "server/area/image_io.h"
#include "server/eval/plots.h"
#include "server/jobs/episode_codec.h"
#include "server/jobs/quote.h"
#include "server/jobs/redact.h"
#include "server/leaderboard/standings.h"
#include "server/leaderboard/submission_text.h"
#include "server/leaderboard/submissions.h"

namespace gnbench {

using namespace submission_text;
namespace fs = std::filesystem;

proto::SubmissionStatus Submissions::StatusOf(const proto::JobInfo& job,
                                              const std::string* quota) const {
  proto::SubmissionStatus st;
  *st.mutable_job() = job;
  Redact(areas_, st.mutable_job());
  const double rate = jobs_.EpisodeRate();
  st.set_episodes_per_s(rate);
  // A hidden split's running success is not told (redact.h): only its progress.
  const bool secret_running = Hidden(job) && JobActive(job.state());
  if (job.done() > 0 && !secret_running)
    st.set_running_success_rate(static_cast<double>(job.successes()) / job.done());
  const int left = job.total() - job.done();
  int position = 0, sharing = 1;
  double running_s = 0;
  const bool waiting = jobs_.QueuePlace(job.id(), &position, &sharing, &running_s);
  std::string eta;
  if (job.state() == proto::JOB_QUEUED || job.state() == proto::JOB_RUNNING) {
    double per_s = 0;
    if (job.remote()) {
      const double elapsed = static_cast<double>(std::time(nullptr) - job.created_unix());
      if (job.done() > 0 && elapsed > 0) per_s = job.done() / elapsed;
    } else if (job.done() > 0 && running_s > 0) {
      per_s = job.done() / running_s;  // its own pace, sharing the workers as it does
    } else if (rate > 0) {
      per_s = rate / std::max(1, sharing);  // the workers go round the jobs in turn
    }
    if (per_s > 0) {
      st.set_eta_s(left / per_s);
      eta = " (ETA " + Duration(st.eta_s()) + ")";
    } else {
      eta = " (ETA once the server has measured its episode rate)";
    }
  }
  if (waiting) st.set_queue_position(position);
  if (quota) {
    st.set_quota(*quota);
  } else if (const SplitState* s = nullptr; FindSplit(job.suite(), job.split(), &s).ok()) {
    st.set_quota(Quota(job.owner(), *s));
  }
  switch (job.state()) {
    case proto::JOB_QUEUED:
      st.set_summary("queued, " + Ordinal(std::max(1, position)) + " in line" + eta);
      break;
    case proto::JOB_RUNNING:
      st.set_summary("running: " + std::to_string(job.done()) + "/" + std::to_string(job.total()) +
                     " episodes" +
                     (secret_running
                          ? " (a hidden split: its success once it ends)"
                          : ", " + Percent(job.successes(), job.done()) + " success so far") +
                     eta);
      break;
    case proto::JOB_DONE:
      st.set_summary("finished: " + Percent(job.successes(), job.total()) + " success (" +
                     std::to_string(job.successes()) + "/" + std::to_string(job.total()) + ")");
      break;
    case proto::JOB_CANCELLED:
      st.set_summary("cancelled: " + job.error() + " (not ranked)");
      break;
    default:
      st.set_summary("failed: " + job.error() + " (not ranked)");
  }
  return st;
}

grpc::Status Submissions::ScoreOf(const proto::JobInfo& job, proto::Score* out) {
  {
    std::lock_guard<std::mutex> lock(score_mu_);
    if (auto it = scores_.find(job.id()); it != scores_.end()) {
      *out = it->second;
      return grpc::Status::OK;
    }
  }
  std::shared_ptr<const proto::JobReport> report;
  if (grpc::Status s = jobs_.Report(job.id(), &report); !s.ok()) return s;
  std::vector<proto::EpisodeResult> episodes;
  try {
    episodes = store_.LoadEpisodes(job.id());
  } catch (const StoreError& e) {
    return {grpc::StatusCode::UNAVAILABLE, e.what()};
  }
  *out = gnbench::ScoreOf(*report, episodes);
  std::lock_guard<std::mutex> lock(score_mu_);
  scores_[job.id()] = *out;
  return grpc::Status::OK;
}

grpc::Status Submissions::Get(const std::string& id, proto::GetSubmissionResponse* out) {
  if (id.empty()) return Invalid("id: empty");
  std::shared_ptr<Job> job;
  if (grpc::Status s = jobs_.Find(id, &job); !s.ok()) return s;
  const proto::JobInfo info = jobs_.Snapshot(job).job();
  if (info.suite().empty())
    return {grpc::StatusCode::NOT_FOUND, "id: " + Quote(id) + " is a job, not a submission"};
  *out->mutable_submission() = StatusOf(info);
  if (info.state() == proto::JOB_DONE) {
    if (grpc::Status s = ScoreOf(info, out->mutable_score()); !s.ok()) return s;
    std::shared_ptr<const proto::JobReport> report;
    if (grpc::Status s = jobs_.Report(id, &report); !s.ok()) return s;
    *out->mutable_report() = *report;
    Redact(areas_, out->mutable_report());
    if (Hidden(info)) out->mutable_score()->clear_outcomes();
  }
  return grpc::Status::OK;
}

grpc::Status Submissions::List(const proto::ListSubmissionsRequest& request,
                               proto::ListSubmissionsResponse* out) {
  if (request.suite().empty() && !request.split().empty())
    return Invalid("split: give its suite too");
  if (!request.suite().empty()) {
    // An empty split asks for every split of the suite: only the suite must be known.
    const SplitState* s = nullptr;
    const std::string split =
        request.split().empty() ? FirstSplit(request.suite()) : request.split();
    if (grpc::Status st = FindSplit(request.suite(), split, &s); !st.ok()) return st;
  }
  if (!request.owner().empty() && !known_owner_(request.owner()))
    return Invalid("owner: unknown owner " + Quote(request.owner()) + " (not a token's name)");
  // One read of the jobs, and each owner's quota of a split counted once from it.
  const std::vector<proto::JobInfo> all = jobs_.List(request.owner());
  std::map<std::string, std::string> quotas;  // by owner and split
  for (const proto::JobInfo& j : all) {
    if (j.suite().empty()) continue;
    if (!request.suite().empty() && j.suite() != request.suite()) continue;
    if (!request.split().empty() && j.split() != request.split()) continue;
    if (request.active() && j.state() != proto::JOB_QUEUED && j.state() != proto::JOB_RUNNING)
      continue;
    const std::string key = j.owner() + "\n" + j.suite() + "/" + j.split();
    auto q = quotas.find(key);
    if (q == quotas.end()) {
      const SplitState* s = nullptr;
      q = quotas
              .emplace(key,
                       FindSplit(j.suite(), j.split(), &s).ok() ? Quota(j.owner(), *s, &all) : "")
              .first;
    }
    *out->add_submissions() = StatusOf(j, &q->second);
  }
  return grpc::Status::OK;
}

grpc::Status Submissions::Standings(const proto::StandingsRequest& request,
                                    proto::StandingsResponse* out) {
  const SplitState* s = nullptr;
  if (grpc::Status st = FindSplit(request.suite(), request.split(), &s); !st.ok()) return st;
  const std::string key = request.suite() + "/" + request.split();
  const uint64_t generation = jobs_.EndedCount();
  {
    std::lock_guard<std::mutex> lock(standings_mu_);
    if (auto it = standings_.find(key); it != standings_.end() && it->second.first == generation) {
      *out = it->second.second;
      return grpc::Status::OK;
    }
  }
  out->set_suite(request.suite());
  out->set_split(request.split());
  out->set_digest(s->info.digest());
  std::vector<std::pair<proto::JobInfo, proto::Score>> entries;
  for (proto::JobInfo& j : jobs_.List("")) {
    if (j.suite() != request.suite() || j.split() != request.split() ||
        j.digest() != s->info.digest() || j.state() != proto::JOB_DONE)
      continue;
    proto::Score score;
    if (grpc::Status st = ScoreOf(j, &score); !st.ok()) return st;
    Redact(areas_, &j);
    entries.emplace_back(std::move(j), std::move(score));
  }
  for (proto::StandingRow& r : Rank(std::move(entries))) {
    if (s->split->hidden) r.mutable_score()->clear_outcomes();
    *out->add_rows() = std::move(r);
  }
  std::lock_guard<std::mutex> lock(standings_mu_);
  standings_[key] = {generation, *out};
  return grpc::Status::OK;
}

}  // namespace gnbench
