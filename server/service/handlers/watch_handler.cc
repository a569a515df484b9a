#include "server/service/handlers/watch_handler.h"

#include "server/jobs/redact.h"

namespace gnbench {

grpc::Status HandleWatch(const ServiceContext& ctx, const Caller& caller,
                         const proto::WatchRequest& request, EventSink& out) {
  if (request.job().empty()) return {grpc::StatusCode::INVALID_ARGUMENT, "job: empty"};
  std::shared_ptr<Job> job;
  if (grpc::Status s = ctx.jobs.Find(request.job(), &job, /*episodes=*/true); !s.ok()) return s;
  proto::JobEvent first = ctx.jobs.Snapshot(job);
  std::string reader;
  if (grpc::Status s = AuthorizeRead(ctx, caller, &first.job(), &reader); !s.ok()) return s;
  // The first event tells the job as it stands; then every episode this server has seen finish
  // (the earlier ones at once, each with the counts after it), then the last event.
  size_t cursor = 0;
  Redact(ctx.areas, &first);
  if (!out.Write(first)) return grpc::Status::OK;
  for (;;) {
    if (out.Cancelled()) return {grpc::StatusCode::CANCELLED, "the client went away"};
    std::vector<proto::JobEvent> events;
    const bool ended = ctx.jobs.WaitEvents(job, &cursor, &events, std::chrono::milliseconds(250));
    for (proto::JobEvent& e : events) {
      Redact(ctx.areas, &e);
      if (!out.Write(e)) return grpc::Status::OK;
    }
    if (ended) return grpc::Status::OK;
  }
}

}  // namespace gnbench
