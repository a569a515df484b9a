#include "server/service/handlers/remote_run_handler.h"

#include <thread>

#include "server/service/remote_agent.h"

namespace gnbench {
namespace {

using Stream = RemoteStream;
using Clock = std::chrono::steady_clock;

grpc::Status Invalid(const std::string& m) { return {grpc::StatusCode::INVALID_ARGUMENT, m}; }

}  // namespace

grpc::Status HandleRemoteRun(const ServiceContext& ctx, grpc::ServerContext& context,
                             Stream* stream) {
  std::string owner;
  if (grpc::Status s = ctx.tokens.Authenticate(context, &owner); !s.ok()) return s;
  proto::AgentMessage first;
  if (!stream->Read(&first))
    return {grpc::StatusCode::CANCELLED, "the client closed the stream before 'start'"};
  if (!first.has_start()) return Invalid("start: the first message must be 'start'");
  const proto::RemoteStart& start = first.start();
  CameraSpec camera;
  if (start.width() != 0) camera.width = start.width();
  if (start.height() != 0) camera.height = start.height();
  if (start.width() < 0 || camera.width > ctx.limits.max_image_side) {
    return Invalid("start.width: must be 1.." + std::to_string(ctx.limits.max_image_side) +
                   ", got " + std::to_string(start.width()));
  }
  if (start.height() < 0 || camera.height > ctx.limits.max_image_side) {
    return Invalid("start.height: must be 1.." + std::to_string(ctx.limits.max_image_side) +
                   ", got " + std::to_string(start.height()));
  }
  int timeout_ms = start.step_timeout_ms() == 0 ? 5000 : start.step_timeout_ms();
  if (timeout_ms < 1 || timeout_ms > ctx.limits.max_step_timeout_ms) {
    return Invalid("start.step_timeout_ms: must be 1.." +
                   std::to_string(ctx.limits.max_step_timeout_ms) + ", got " +
                   std::to_string(start.step_timeout_ms()));
  }
  std::shared_ptr<Job> job;
  if (grpc::Status s = ctx.jobs.CreateRemote(owner, start.spec(), &job); !s.ok()) return s;

  Mailbox mailbox;
  std::thread reader([&] {
    proto::AgentMessage m;
    while (stream->Read(&m)) {
      if (m.has_action()) mailbox.Push(m.action());
    }
    mailbox.Close("client disconnected");
  });
  grpc::Status status = grpc::Status::OK;
  {
    Outbox outbox(stream);
    proto::ServerMessage started;
    *started.mutable_started() = job->info;
    outbox.Send(started);
    RemoteAgent agent(start.spec().agent(), mailbox, outbox, std::chrono::milliseconds(timeout_ms),
                      camera.clip);
    EpisodeOptions options = job->expanded.episode;
    options.camera = camera;
    const std::string ended =
        RunRemoteEpisodes(ctx.areas, ctx.jobs, job, options, mailbox, outbox, agent);
    const auto grace = Clock::now() + std::chrono::milliseconds(timeout_ms);
    if (ended.empty()) {
      proto::ServerMessage fm;
      *fm.mutable_finished() = ctx.jobs.Snapshot(job).job();
      outbox.Send(fm);
      if (!outbox.Drain(grace)) context.TryCancel();
    } else {
      if (ended != "cancelled") ctx.jobs.EndRemote(job, proto::JOB_CANCELLED, ended);
      status = {grpc::StatusCode::CANCELLED, "job " + job->info.id() + ": " + ended};
      if (!outbox.Drain(grace)) context.TryCancel();
    }
    // The client closes its side after 'finished'; one that does not is cut off.
    std::string why;
    proto::RemoteAction unused;
    if (!mailbox.Wait(-1, -1, grace, &unused, &why) && why == "agent timeout") context.TryCancel();
  }  // the outbox's thread ends here (a cancelled stream's writes return at once)
  reader.join();
  return status;
}

}  // namespace gnbench
