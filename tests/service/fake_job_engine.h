#pragma once
// A fake of the job engine's interface (server/jobs/job_engine.h) for the handlers' in-process
// tests: jobs held in a list, every call recorded.
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "server/eval/episode.h"
#include "server/jobs/area_registry.h"
#include "server/jobs/job_engine.h"
#include "server/jobs/job_spec.h"

namespace gnbench::testing {

class FakeJobEngine : public JobEngine {
 public:
  std::vector<proto::JobInfo> jobs;     // what List, Find, Cancel and Report know
  std::vector<proto::JobEvent> events;  // what WaitEvents gives, then the job's end
  bool ended = true;                    // WaitEvents: the job ends after the events
  std::vector<std::string> calls;       // "Submit owner quota_key", "List owner", ...
  const AreaRegistry* areas = nullptr;  // CreateRemote's areas
  ServerLimits remote_limits;
  bool allow_hidden = false;  // CreateRemote: a hidden area's spec is admitted
  grpc::Status slot_refusal;  // what AcquireRemoteSlot answers
  std::mutex mu;

  proto::JobInfo& AddJob(const std::string& id, const std::string& owner, const std::string& area) {
    proto::JobInfo j;
    j.set_id(id);
    j.set_owner(owner);
    j.mutable_spec()->add_areas(area);
    j.mutable_spec()->set_seed(42);
    jobs.push_back(j);
    return jobs.back();
  }
  const proto::JobInfo* Known(const std::string& id) const {
    for (const proto::JobInfo& j : jobs)
      if (j.id() == id) return &j;
    return nullptr;
  }
  grpc::Status Unknown(const std::string& id) const {
    return {grpc::StatusCode::NOT_FOUND, "job: no job " + id};
  }

  grpc::Status Submit(const std::string& owner, const std::string& quota_key,
                      const proto::JobSpec& spec, proto::JobInfo* out,
                      const proto::JobInfo*) override {
    calls.push_back("Submit " + owner + " " + quota_key);
    out->set_id("job-000001-fake");
    out->set_owner(owner);
    *out->mutable_spec() = spec;
    return grpc::Status::OK;
  }
  grpc::Status Cancel(const std::string& caller, bool check_owner, const std::string& id,
                      proto::JobInfo* out) override {
    calls.push_back("Cancel " + caller + (check_owner ? " checked " : " unchecked ") + id);
    const proto::JobInfo* j = Known(id);
    if (!j) return Unknown(id);
    *out = *j;
    return grpc::Status::OK;
  }
  std::vector<proto::JobInfo> List(const std::string& owner) override {
    calls.push_back("List " + owner);
    std::vector<proto::JobInfo> out;
    for (const proto::JobInfo& j : jobs)
      if (owner.empty() || j.owner() == owner) out.push_back(j);
    return out;
  }
  grpc::Status Report(const std::string& id,
                      std::shared_ptr<const proto::JobReport>* out) override {
    calls.push_back("Report " + id);
    const proto::JobInfo* j = Known(id);
    if (!j) return Unknown(id);
    auto r = std::make_shared<proto::JobReport>();
    *r->mutable_job() = *j;
    r->set_markdown("# the report of " + id);
    r->set_json("{}");
    *out = r;
    return grpc::Status::OK;
  }
  grpc::Status Find(const std::string& id, std::shared_ptr<Job>* out, bool episodes) override {
    calls.push_back("Find " + id + (episodes ? " with episodes" : ""));
    const proto::JobInfo* j = Known(id);
    if (!j) return Unknown(id);
    *out = std::make_shared<Job>();
    (*out)->info = *j;
    return grpc::Status::OK;
  }
  bool WaitEvents(const std::shared_ptr<Job>&, size_t* cursor, std::vector<proto::JobEvent>* out,
                  std::chrono::milliseconds) override {
    for (; *cursor < events.size(); ++*cursor) out->push_back(events[*cursor]);
    return ended;
  }
  proto::JobEvent Snapshot(const std::shared_ptr<Job>& job) override {
    proto::JobEvent e;
    *e.mutable_job() = job->info;
    return e;
  }
  // A remote run: the spec expanded over `areas` (set by the test), as the real engine does.
  grpc::Status CreateRemote(const std::string& owner, const std::string& quota_key,
                            const proto::JobSpec& spec, std::shared_ptr<Job>* out,
                            const proto::JobInfo*) override {
    calls.push_back("CreateRemote " + owner + " " + quota_key);
    if (!areas) return {grpc::StatusCode::UNIMPLEMENTED, "fake: no areas"};
    auto job = std::make_shared<Job>();
    if (grpc::Status s =
            ExpandJob(spec, *areas, remote_limits, nullptr, &job->expanded, allow_hidden);
        !s.ok())
      return s;
    job->info.set_id("job-000002-fake");
    job->info.set_owner(owner);
    *job->info.mutable_spec() = spec;
    job->info.set_total(job->expanded.total);
    *out = job;
    return grpc::Status::OK;
  }
  grpc::Status AcquireRemoteSlot(const std::string& key) override {
    calls.push_back("AcquireRemoteSlot " + key);
    return slot_refusal;
  }
  void ReleaseRemoteSlot(const std::string& key) override {
    calls.push_back("ReleaseRemoteSlot " + key);
  }
  grpc::Status FinishRemoteEpisode(const std::shared_ptr<Job>& job, int index,
                                   const EpisodeRecord& rec) override {
    std::lock_guard<std::mutex> lock(mu);
    calls.push_back("FinishRemoteEpisode " + std::to_string(index) + " " +
                    OutcomeName(rec.outcome));
    job->info.set_done(job->info.done() + 1);
    return grpc::Status::OK;
  }
  void EndRemote(const std::shared_ptr<Job>&, proto::JobState state,
                 const std::string& why) override {
    calls.push_back("EndRemote " + proto::JobState_Name(state) + " " + why);
  }
  bool IsCancelled(const std::shared_ptr<Job>&) override { return false; }
  grpc::Status Lease(const std::string& worker, const std::string& holder,
                     std::chrono::milliseconds wait, proto::EpisodeLease*) override {
    calls.push_back("Lease " + worker + " by " + holder + " " + std::to_string(wait.count()) +
                    " ms");
    return grpc::Status::OK;
  }
  bool WaitForWork(std::chrono::milliseconds timeout) override {
    std::this_thread::sleep_for(timeout);
    return false;
  }
  grpc::Status Renew(const std::string& lease, const std::string& holder) override {
    calls.push_back("Renew " + lease + " by " + holder);
    return grpc::Status::OK;
  }
  grpc::Status Complete(const std::string& lease, const std::string& holder,
                        const proto::EpisodeResult&, const std::string& error) override {
    calls.push_back("Complete " + lease + " by " + holder +
                    (error.empty() ? "" : " failed: " + error));
    return grpc::Status::OK;
  }
  grpc::Status StorageStatus() override { return grpc::Status::OK; }
};

}  // namespace gnbench::testing
