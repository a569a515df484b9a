#include "server/leaderboard/submissions.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <ctime>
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

namespace gnbench {
namespace {

constexpr int64_t kDay = 24 * 3600;

grpc::Status Invalid(const std::string& m) { return {grpc::StatusCode::INVALID_ARGUMENT, m}; }

std::string Num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string Utc(int64_t t) {
  char b[32];
  const std::time_t tt = static_cast<std::time_t>(t);
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&tt));
  return b;
}

std::string Duration(double s) {
  char b[32];
  if (s < 90) {
    std::snprintf(b, sizeof b, "%.0f s", std::max(1.0, s));
  } else if (s < 5400) {
    std::snprintf(b, sizeof b, "%.0f min", s / 60);
  } else {
    std::snprintf(b, sizeof b, "%.1f h", s / 3600);
  }
  return b;
}

std::string Percent(int k, int n) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f%%", n > 0 ? 100.0 * k / n : 0.0);
  return b;
}

std::string Ordinal(int n) {
  const char* suffix = "th";
  if (n % 100 < 11 || n % 100 > 13) {
    if (n % 10 == 1) suffix = "st";
    if (n % 10 == 2) suffix = "nd";
    if (n % 10 == 3) suffix = "rd";
  }
  return std::to_string(n) + suffix;
}

namespace fs = std::filesystem;

bool GraphNavArchitecture(const std::string& agent) {
  return agent == "gtl" || agent == "graphnav" || agent == "graphnav_pf";
}

grpc::Status NotGraphNav(const std::string& field, const std::string& agent) {
  return Invalid(field +
                 ": weights are only for the agents gtl, graphnav and graphnav_pf (the GraphNav "
                 "architecture), not " +
                 Quote(agent));
}

}  // namespace

Submissions::Submissions(std::vector<Suite> suites, const AreaRegistry& areas,
                         const AgentRegistry& agents, JobManager& jobs, JobStore& store,
                         KnownOwner known_owner, const ServerLimits& limits,
                         LeaderboardOptions options)
    : suites_(std::move(suites)),
      areas_(areas),
      agents_(agents),
      jobs_(jobs),
      store_(store),
      known_owner_(std::move(known_owner)),
      limits_(limits),
      options_(std::move(options)) {
  if (options_.secret.empty()) options_.secret = store_.Secret();
  for (const Suite& suite : suites_) {
    for (const SuiteSplit& split : suite.splits) {
      SplitState st;
      st.suite = &suite;
      st.split = &split;
      proto::SuiteSplit& info = st.info;
      info.set_name(split.name);
      info.set_description(split.description);
      info.set_hidden(split.hidden);
      info.set_protocol(split.protocol);
      info.set_max_steps(split.max_steps);
      info.set_daily_submissions(split.hidden ? options_.daily_hidden : options_.daily_public);
      std::string tasks = DescribeTasks(split.tasks);
      if (split.otherwise) tasks += ", else " + DescribeTasks(*split.otherwise);
      info.set_tasks(tasks);
      const std::string key = suite.name + "/" + split.name;
      std::vector<std::string> names = split.hidden ? areas_.HiddenNames() : split.areas;
      std::string why;
      if (split.procgen) {
        const auto it = options_.procgen_areas.find(key);
        names = it == options_.procgen_areas.end() ? std::vector<std::string>() : it->second;
        if (names.empty()) why = options_.procgen_unavailable;
      } else if (names.empty()) {
        why = "no hidden areas on this server (--hidden-maps)";
      }
      for (const std::string& a : names) {
        info.add_areas(a);
        if (why.empty() && (!areas_.Find(a) || areas_.IsHidden(a) != split.hidden))
          why = "area " + a + " is not hosted here (--maps)";
      }
      proto::JobSpec& spec = st.spec;
      for (const std::string& a : names) spec.add_areas(a);
      if (split.otherwise) {
        for (const std::string& a : names) {
          *spec.add_area_tasks() =
              areas_.AuthorsTasksFile(a).empty() ? *split.otherwise : split.tasks;
        }
      } else {
        *spec.mutable_tasks() = split.tasks;
      }
      // Hidden random tasks come from the server's secret: no participant can draw them again.
      const std::string h = Sha256Hex({options_.secret, suite.name, split.name});
      spec.set_seed(split.hidden ? static_cast<uint32_t>(std::stoul(h.substr(0, 7), nullptr, 16))
                                 : split.seed);
      spec.set_protocol(split.protocol);
      spec.set_max_steps(split.max_steps);
      spec.set_agent("suite");
      if (why.empty()) {
        ExpandedJob ex;
        grpc::Status s;
        try {
          s = ExpandJob(spec, areas_, limits, nullptr, &ex, /*allow_hidden=*/true);
        } catch (const std::exception& e) {
          s = {grpc::StatusCode::FAILED_PRECONDITION, e.what()};
        }
        if (!s.ok()) {
          why = s.error_message();
        } else {
          // One file at a time: a hundred floors' files would be half a gigabyte held at once.
          PartsDigest digest;
          digest.Add(suite.text);
          digest.Add(split.name);
          try {
            for (const AreaTasks& at : ex.areas) {
              digest.Add(at.area->name);
              for (const std::string& f : areas_.BundleFiles(at.area->name)) digest.AddFile(f);
              for (const NavTask& t : at.tasks) {
                std::string line = std::to_string(t.id) + " " + Num(t.start.x) + " " +
                                   Num(t.start.y) + " " + Num(t.start.yaw) + " " + t.start_node +
                                   " " + t.goal_node;
                for (const std::string& n : t.plan) line += " " + n;
                digest.Add(line);
              }
            }
            info.set_digest(digest.Hex());
            info.set_episodes(ex.total);
          } catch (const std::invalid_argument& e) {
            why = e.what();
          }
        }
      }
      info.set_available(why.empty());
      info.set_unavailable(why);
      spec.clear_agent();
      splits_[key] = std::move(st);
    }
  }
}

proto::ListSuitesResponse Submissions::ListSuites() const {
  proto::ListSuitesResponse out;
  for (const Suite& suite : suites_) {
    proto::Suite* s = out.add_suites();
    s->set_name(suite.name);
    s->set_version(suite.version);
    s->set_description(suite.description);
    for (const SuiteSplit& split : suite.splits)
      *s->add_splits() = splits_.at(suite.name + "/" + split.name).info;
  }
  return out;
}

grpc::Status Submissions::FindSplit(const std::string& suite, const std::string& split,
                                    const SplitState** out) const {
  bool known_suite = false;
  for (const Suite& s : suites_) known_suite |= s.name == suite;
  if (!known_suite) {
    std::string names;
    for (const Suite& s : suites_) names += (names.empty() ? "" : ", ") + s.name;
    return {grpc::StatusCode::NOT_FOUND,
            "suite: unknown suite " + Quote(suite) + " (this server has: " + names + ")"};
  }
  auto it = splits_.find(suite + "/" + split);
  if (it == splits_.end()) {
    std::string names;
    for (const auto& [key, st] : splits_) {
      if (st.suite->name == suite) names += (names.empty() ? "" : ", ") + st.split->name;
    }
    return {grpc::StatusCode::NOT_FOUND,
            "split: " + suite + " has no split " + Quote(split) + " (it has: " + names + ")"};
  }
  *out = &it->second;
  return grpc::Status::OK;
}

std::string Submissions::FirstSplit(const std::string& suite) const {
  for (const Suite& s : suites_) {
    if (s.name == suite) return s.splits.front().name;
  }
  return "";
}

grpc::Status Submissions::CheckEntry(const proto::Entry& e) const {
  if (e.name().empty()) return Invalid("entry.name: empty (the method's name, as ranked)");
  if (e.name().size() > 64) return Invalid("entry.name: over 64 characters: " + Quote(e.name()));
  for (const std::string* f : {&e.name(), &e.url(), &e.description()}) {
    for (unsigned char c : *f) {
      if (c < 0x20 && c != '\n')
        return Invalid(std::string(f == &e.name()  ? "entry.name"
                                   : f == &e.url() ? "entry.url"
                                                   : "entry.description") +
                       ": a control character");
    }
  }
  if (!e.url().empty()) {
    if (e.url().size() > 300) return Invalid("entry.url: over 300 characters");
    if (e.url().rfind("https://", 0) != 0 && e.url().rfind("http://", 0) != 0)
      return Invalid("entry.url: " + Quote(e.url()) + " is not an http(s) address");
  }
  if (e.description().size() > 1000) return Invalid("entry.description: over 1000 characters");
  return grpc::Status::OK;
}

bool Submissions::Counts(const proto::JobInfo& j, const SplitState& s, int64_t now) {
  // A failed submission (the server's fault: it stopped during a remote run, its storage was
  // lost) is not the owner's and does not count. A cancelled one does, whoever cancelled it (its
  // owner, or a remote agent that left): else a hidden split could be probed by watching a run's
  // running success and cancelling it.
  return j.suite() == s.suite->name && j.split() == s.split->name &&
         j.created_unix() > now - kDay && j.state() != proto::JOB_FAILED;
}

grpc::Status Submissions::CheckDaily(const std::string& owner, const SplitState& s) const {
  const int limit = s.info.daily_submissions();
  if (limit <= 0) return grpc::Status::OK;
  const int64_t now = static_cast<int64_t>(std::time(nullptr));
  std::vector<int64_t> recent;
  for (const proto::JobInfo& j : jobs_.List(owner)) {
    if (Counts(j, s, now)) recent.push_back(j.created_unix());
  }
  if (static_cast<int>(recent.size()) < limit) return grpc::Status::OK;
  std::sort(recent.begin(), recent.end());
  const int64_t next = recent[recent.size() - static_cast<size_t>(limit)] + kDay;
  return {grpc::StatusCode::RESOURCE_EXHAUSTED,
          "daily limit: " + owner + " has made " + std::to_string(recent.size()) + " of " +
              std::to_string(limit) + " submissions to " + s.suite->name + "/" + s.split->name +
              " in the last 24 hours; the next is allowed at " + Utc(next) + " (in " +
              Duration(static_cast<double>(next - now)) + ")"};
}

std::string Submissions::Quota(const std::string& owner, const SplitState& s,
                               const std::vector<proto::JobInfo>* jobs) const {
  const int limit = s.info.daily_submissions();
  if (limit <= 0) return "unlimited submissions to " + s.suite->name + "/" + s.split->name;
  const int64_t now = static_cast<int64_t>(std::time(nullptr));
  int used = 0;
  if (jobs) {
    for (const proto::JobInfo& j : *jobs) used += j.owner() == owner && Counts(j, s, now);
  } else {
    for (const proto::JobInfo& j : jobs_.List(owner)) used += Counts(j, s, now);
  }
  return std::to_string(std::max(0, limit - used)) + " of " + std::to_string(limit) + " left today";
}

bool Submissions::Hidden(const proto::JobInfo& job) const { return OnHiddenArea(areas_, job); }

grpc::Status Submissions::OpenSplit(const std::string& suite, const std::string& split,
                                    const proto::Entry& entry, const SplitState** out) const {
  if (grpc::Status st = FindSplit(suite, split, out); !st.ok()) return st;
  if (!(*out)->info.available()) {
    return {grpc::StatusCode::FAILED_PRECONDITION,
            "split: " + suite + "/" + split + " is unavailable: " + (*out)->info.unavailable()};
  }
  return CheckEntry(entry);
}

proto::JobInfo Submissions::Tag(const SplitState& s, const proto::Entry& entry,
                                const std::string& method) {
  proto::JobInfo tag;
  tag.set_suite(s.suite->name);
  tag.set_split(s.split->name);
  tag.set_digest(s.info.digest());
  *tag.mutable_entry() = entry;
  tag.set_method(method);
  return tag;
}

grpc::Status Submissions::Submit(const std::string& owner, const std::string& quota_key,
                                 const proto::SubmitEntryRequest& request,
                                 proto::SubmissionStatus* out) {
  const SplitState* s = nullptr;
  if (grpc::Status st = OpenSplit(request.suite(), request.split(), request.entry(), &s); !st.ok())
    return st;
  if (request.agent().empty()) return Invalid("agent: empty (a built-in agent of the server)");
  proto::JobSpec spec = s->spec;
  spec.set_agent(request.agent());
  proto::JobInfo tag = Tag(*s, request.entry(), "builtin");
  if (!request.weights().empty()) {
    // A set sent with UploadWeights, checked again as this agent loads it.
    if (!GraphNavArchitecture(request.agent())) return NotGraphNav("agent", request.agent());
    static const std::regex kDigest("[0-9a-f]{64}");
    const fs::path dir = fs::path(options_.weights_dir) / request.weights();
    if (!std::regex_match(request.weights(), kDigest) || !fs::is_directory(dir)) {
      return {grpc::StatusCode::NOT_FOUND, "weights: no weight set " + Quote(request.weights()) +
                                               " on this server (send it with UploadWeights)"};
    }
    if (grpc::Status st = CheckWeights(request.agent(), dir.string()); !st.ok()) return st;
    tag.set_method("weights");
    tag.set_weights(request.weights());
  }
  proto::JobInfo job;
  {
    std::lock_guard<std::mutex> lock(limit_mu_);
    if (grpc::Status st = CheckDaily(owner, *s); !st.ok()) return st;
    if (grpc::Status st = jobs_.Submit(owner, quota_key, spec, &job, &tag); !st.ok()) return st;
  }
  *out = StatusOf(job);
  return grpc::Status::OK;
}

grpc::Status Submissions::CheckWeights(const std::string& agent, const std::string& dir) const {
  // Checked as the agent loads them: every file it needs present, each a well-formed network of
  // its kind and shapes. The files are data: nothing in them is run.
  try {
    agents_.Make(AgentSpec{agent, dir});
  } catch (const std::exception& e) {
    std::string why = e.what();
    for (size_t at; (at = why.find(dir + "/")) != std::string::npos;) why.erase(at, dir.size() + 1);
    for (size_t at; (at = why.find(dir)) != std::string::npos;)
      why.replace(at, dir.size(), "the weights");
    // The loader's words, which may hold bytes of the files: printable and at most 300.
    for (char& c : why) {
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
    }
    if (why.size() > 300) why = why.substr(0, 300) + "...";
    return Invalid("weights: " + why);
  }
  return grpc::Status::OK;
}

grpc::Status Submissions::UploadWeights(const std::function<bool(proto::WeightChunk*)>& next,
                                        proto::WeightSet* out) {
  if (options_.weights_dir.empty())
    return {grpc::StatusCode::FAILED_PRECONDITION, "weights: this server takes no weight files"};
  // Written to a folder of its own as it comes (never held in memory), then kept under its
  // digest once it is whole and checked.
  static std::atomic<int> uploads{0};
  const fs::path staging =
      fs::path(options_.weights_dir) /
      ("upload-" + std::to_string(::getpid()) + "-" + std::to_string(++uploads));
  std::error_code ec;
  fs::create_directories(staging, ec);
  struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code e;
      if (!dir.empty()) fs::remove_all(dir, e);
    }
  } cleanup{staging};
  static const std::regex kName(R"((cf|fd|tl|tr|s|gln)(\.[2-9]|\.[1-9][0-9])?\.gnw)");
  std::string agent, current;
  std::set<std::string> names;
  std::ofstream file;
  int64_t total = 0;
  proto::WeightChunk chunk;
  for (int i = 0; next(&chunk); ++i) {
    const std::string field = "chunk " + std::to_string(i);
    if (i == 0) {
      agent = chunk.agent();
      if (!GraphNavArchitecture(agent)) return NotGraphNav(field + ".agent", agent);
    } else if (!chunk.agent().empty() && chunk.agent() != agent) {
      return Invalid(field + ".agent: the first chunk named " + agent);
    }
    if (chunk.name() != current) {
      // Only the names a models folder uses: no path, nothing but a network's file.
      if (!std::regex_match(chunk.name(), kName)) {
        return Invalid(field + ".name: " + Quote(chunk.name()) +
                       " is not a network file of a models folder (cf, fd, tl, tr, s or gln, "
                       "then .N for a further ensemble member, then .gnw)");
      }
      if (!names.insert(chunk.name()).second) {
        return Invalid(field + ".name: " + chunk.name() +
                       " again after another file (send each file's chunks in a row)");
      }
      file.close();
      current = chunk.name();
      file.open(staging / current, std::ios::binary);
    }
    total += static_cast<int64_t>(chunk.data().size());
    if (total > options_.max_weights_bytes) {
      return {grpc::StatusCode::RESOURCE_EXHAUSTED, "weights: over the server's limit of " +
                                                        std::to_string(options_.max_weights_bytes) +
                                                        " bytes (--max-weights-bytes)"};
    }
    file.write(chunk.data().data(), static_cast<std::streamsize>(chunk.data().size()));
    if (!file) {
      return {grpc::StatusCode::RESOURCE_EXHAUSTED,
              "weights: cannot store " + current + " in --weights-dir (disk full?)"};
    }
  }
  file.close();
  if (names.empty()) return Invalid("weights: no file sent");
  for (const std::string& n : names) out->add_files(n);  // sorted
  try {
    out->set_digest(FolderDigest(staging.string()));
  } catch (const std::invalid_argument& e) {
    return {grpc::StatusCode::UNAVAILABLE, std::string("weights: ") + e.what()};
  }
  out->set_bytes(total);
  if (grpc::Status s = CheckWeights(agent, staging.string()); !s.ok()) return s;
  const fs::path dir = fs::path(options_.weights_dir) / out->digest();
  std::lock_guard<std::mutex> lock(weights_mu_);
  if (fs::is_directory(dir)) return grpc::Status::OK;  // the same set, sent before
  fs::rename(staging, dir, ec);
  if (ec) return {grpc::StatusCode::UNAVAILABLE, "weights: cannot keep the set: " + ec.message()};
  cleanup.dir.clear();
  return grpc::Status::OK;
}

grpc::Status Submissions::AdmitRemote(const std::string& owner, const proto::RemoteStart& start,
                                      const Create& create) {
  const SplitState* s = nullptr;
  if (grpc::Status st = OpenSplit(start.suite(), start.split(), start.entry(), &s); !st.ok())
    return st;
  const proto::JobSpec& given = start.spec();
  if (given.areas_size() > 0 || given.has_tasks() || given.area_tasks_size() > 0 ||
      given.seed() != 0 || given.max_steps() != 0 || given.protocol() != 0) {
    return Invalid(
        "start.spec: a suite's split fixes the areas, tasks, seed, protocol and step "
        "limit; give only spec.agent");
  }
  proto::JobSpec spec = s->spec;
  spec.set_agent(given.agent());
  const proto::JobInfo tag = Tag(*s, start.entry(), "remote");
  std::lock_guard<std::mutex> lock(limit_mu_);
  if (grpc::Status st = CheckDaily(owner, *s); !st.ok()) return st;
  return create(spec, tag);
}

proto::SubmissionStatus Submissions::StatusOf(const proto::JobInfo& job,
                                              const std::string* quota) const {
  proto::SubmissionStatus st;
  *st.mutable_job() = job;
  Redact(areas_, st.mutable_job());
  const double rate = jobs_.EpisodeRate();
  st.set_episodes_per_s(rate);
  if (job.done() > 0)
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
                     " episodes, " + Percent(job.successes(), job.done()) + " success so far" +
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

grpc::Status Submissions::EpisodePicture(const std::string& id, int index, std::string* png) {
  std::shared_ptr<Job> job;
  if (grpc::Status s = jobs_.Find(id, &job); !s.ok()) return s;
  const proto::JobInfo info = jobs_.Snapshot(job).job();
  if (info.suite().empty())
    return {grpc::StatusCode::NOT_FOUND, "id: " + Quote(id) + " is a job, not a submission"};
  if (Hidden(info)) {
    return {grpc::StatusCode::PERMISSION_DENIED,
            "id: " + id + " ran on a hidden split: no episode pictures"};
  }
  if (info.state() != proto::JOB_DONE) {
    return {grpc::StatusCode::FAILED_PRECONDITION, "id: " + id + " has not finished (" +
                                                       std::to_string(info.done()) + "/" +
                                                       std::to_string(info.total()) + " episodes)"};
  }
  if (index < 0 || index >= info.total()) {
    return {grpc::StatusCode::NOT_FOUND, "episode: " + std::to_string(index) + " is not in 0.." +
                                             std::to_string(info.total() - 1)};
  }
  ExpandedJob ex;
  if (grpc::Status s = ExpandJob(info.spec(), areas_, limits_, nullptr, &ex, true); !s.ok())
    return {grpc::StatusCode::FAILED_PRECONDITION, "id: " + id + ": " + s.error_message()};
  const AreaTasks* at = nullptr;
  int k = index;
  for (const AreaTasks& a : ex.areas) {
    if (k < static_cast<int>(a.tasks.size())) {
      at = &a;
      break;
    }
    k -= static_cast<int>(a.tasks.size());
  }
  std::vector<proto::EpisodeResult> episodes;
  try {
    episodes = store_.LoadEpisodes(id);
  } catch (const StoreError& e) {
    return {grpc::StatusCode::UNAVAILABLE, e.what()};
  }
  for (const proto::EpisodeResult& e : episodes) {
    if (e.index() != index) continue;
    const EpisodeRecord record = DecodeEpisode(e);
    if (record.outcome == Outcome::kNoPlan || record.outcome == Outcome::kInvalid)
      return {grpc::StatusCode::NOT_FOUND, "episode: " + std::to_string(index) + " never ran"};
    *png = EncodePngRgb(EpisodePainter(*at->area).Paint(at->tasks[k], record));
    return grpc::Status::OK;
  }
  return {grpc::StatusCode::NOT_FOUND, "episode: " + std::to_string(index) + " is not stored"};
}

}  // namespace gnbench
