#include "server/service/handlers/remote_run_handler.h"

#include <future>
#include <thread>

#include "server/jobs/redact.h"
#include "server/leaderboard/submissions.h"
#include "server/service/remote_agent.h"

namespace gnbench {
namespace {

using Clock = std::chrono::steady_clock;

grpc::Status Invalid(const std::string& m) { return {grpc::StatusCode::INVALID_ARGUMENT, m}; }

// The first message within the start deadline: a stream that never sends one is cut.
grpc::Status ReadStart(const ServiceContext& ctx, AgentStream& stream, proto::AgentMessage* first) {
  std::promise<bool> read;
  std::future<bool> got = read.get_future();
  std::thread first_read([&] { read.set_value(stream.Read(first)); });
  const auto deadline = std::chrono::milliseconds(ctx.limits.remote_start_timeout_ms);
  const bool timed_out = got.wait_for(deadline) == std::future_status::timeout;
  if (timed_out) {
    // A blocked Read ends only with the call, so the reason goes first as a message of its own
    // (a write beside one pending read is allowed), then the stream is cut.
    const std::string why = "start: no 'start' message within " + std::to_string(deadline.count()) +
                            " ms of the stream's opening";
    proto::ServerMessage m;
    m.set_error(why);
    stream.Write(m);
    stream.Cancel();  // the pending Read returns
    first_read.join();
    return {grpc::StatusCode::DEADLINE_EXCEEDED, why};
  }
  first_read.join();
  if (!got.get())
    return {grpc::StatusCode::CANCELLED, "the client closed the stream before 'start'"};
  if (!first->has_start()) return Invalid("start: the first message must be 'start'");
  return grpc::Status::OK;
}

// The start message's image size and step timeout, checked against the server's limits.
grpc::Status CheckStart(const ServiceContext& ctx, const proto::RemoteStart& start,
                        CameraSpec* camera, int* timeout_ms) {
  if (start.width() != 0) camera->width = start.width();
  if (start.height() != 0) camera->height = start.height();
  if (start.width() < 0 || camera->width > ctx.limits.max_image_side) {
    return Invalid("start.width: must be 1.." + std::to_string(ctx.limits.max_image_side) +
                   ", got " + std::to_string(start.width()));
  }
  if (start.height() < 0 || camera->height > ctx.limits.max_image_side) {
    return Invalid("start.height: must be 1.." + std::to_string(ctx.limits.max_image_side) +
                   ", got " + std::to_string(start.height()));
  }
  *timeout_ms = start.step_timeout_ms() == 0 ? 5000 : start.step_timeout_ms();
  if (*timeout_ms < 1 || *timeout_ms > ctx.limits.max_step_timeout_ms) {
    return Invalid("start.step_timeout_ms: must be 1.." +
                   std::to_string(ctx.limits.max_step_timeout_ms) + ", got " +
                   std::to_string(start.step_timeout_ms()));
  }
  return grpc::Status::OK;
}

grpc::Status CreateJob(const ServiceContext& ctx, const std::string& owner,
                       const std::string& quota_key, const proto::RemoteStart& start,
                       std::shared_ptr<Job>* job) {
  if (start.suite().empty() && start.split().empty())
    return ctx.jobs.CreateRemote(owner, quota_key, start.spec(), job);
  // A leaderboard submission: the suite's split gives the spec.
  if (!ctx.submissions) return {grpc::StatusCode::NOT_FOUND, "suite: this server has no suites"};
  return ctx.submissions->AdmitRemote(
      owner, start, [&](const proto::JobSpec& spec, const proto::JobInfo& tag) {
        return ctx.jobs.CreateRemote(owner, quota_key, spec, job, &tag);
      });
}

// Runs the job's episodes with the client as the agent, then says how it ended.
grpc::Status RunJob(const ServiceContext& ctx, AgentStream& stream, const std::shared_ptr<Job>& job,
                    const std::string& agent_name, const CameraSpec& camera, int timeout_ms) {
  Mailbox mailbox;
  std::thread reader([&] {
    proto::AgentMessage m;
    while (stream.Read(&m)) {
      if (m.has_action()) mailbox.Push(m.action());
    }
    mailbox.Close("client disconnected");
  });
  grpc::Status status = grpc::Status::OK;
  {
    Outbox outbox(&stream);
    proto::ServerMessage started;
    *started.mutable_started() = job->info;
    Redact(ctx.areas, started.mutable_started());
    outbox.Send(started);
    RemoteAgent agent(agent_name, mailbox, outbox, std::chrono::milliseconds(timeout_ms),
                      camera.clip);
    EpisodeOptions options = job->expanded.episode;
    options.camera = camera;
    const std::string ended =
        RunRemoteEpisodes(ctx.areas, ctx.jobs, job, options, mailbox, outbox, agent);
    const auto grace = Clock::now() + std::chrono::milliseconds(timeout_ms);
    if (ended.empty()) {
      proto::ServerMessage fm;
      *fm.mutable_finished() = ctx.jobs.Snapshot(job).job();
      Redact(ctx.areas, fm.mutable_finished());
      outbox.Send(fm);
    } else if (ended == "storage") {  // the run has failed, saying what was stored
      const grpc::Status s = ctx.jobs.StorageStatus();
      status = {s.ok() ? grpc::StatusCode::UNAVAILABLE : s.error_code(),
                "job " + job->info.id() + ": " + ctx.jobs.Snapshot(job).job().error()};
    } else {
      if (ended != "cancelled") ctx.jobs.EndRemote(job, proto::JOB_CANCELLED, ended);
      status = {grpc::StatusCode::CANCELLED, "job " + job->info.id() + ": " + ended};
    }
    if (!outbox.Drain(grace)) stream.Cancel();
    // The client closes its side after 'finished'; one that does not is cut off.
    std::string why;
    proto::RemoteAction unused;
    if (!mailbox.Wait(-1, -1, grace, &unused, &why) && why == "agent timeout") stream.Cancel();
  }  // the outbox's thread ends here (a cancelled stream's writes return at once)
  reader.join();
  return status;
}

}  // namespace

grpc::Status HandleRemoteRun(const ServiceContext& ctx, const Caller& caller, AgentStream& stream) {
  std::string owner;
  if (grpc::Status s = ctx.tokens.Authenticate(caller, &owner); !s.ok()) return s;
  const std::string quota_key = ctx.tokens.QuotaKey(caller, owner);
  if (grpc::Status s = ctx.jobs.AcquireRemoteSlot(quota_key); !s.ok()) return s;
  struct Slot {
    JobEngine& jobs;
    const std::string& key;
    ~Slot() { jobs.ReleaseRemoteSlot(key); }
  } slot{ctx.jobs, quota_key};
  proto::AgentMessage first;
  if (grpc::Status s = ReadStart(ctx, stream, &first); !s.ok()) return s;
  const proto::RemoteStart& start = first.start();
  CameraSpec camera;
  int timeout_ms = 0;
  if (grpc::Status s = CheckStart(ctx, start, &camera, &timeout_ms); !s.ok()) return s;
  std::shared_ptr<Job> job;
  if (grpc::Status s = CreateJob(ctx, owner, quota_key, start, &job); !s.ok()) return s;
  return RunJob(ctx, stream, job, start.spec().agent(), camera, timeout_ms);
}

}  // namespace gnbench
