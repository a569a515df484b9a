#include "server/service/handlers/watch_handler.h"

#include "server/jobs/redact.h"

namespace gnbench {

grpc::Status HandleWatch(const ServiceContext& ctx, grpc::ServerContext& context,
                         const proto::WatchRequest& request,
                         grpc::ServerWriter<proto::JobEvent>* writer) {
  if (request.job().empty()) return {grpc::StatusCode::INVALID_ARGUMENT, "job: empty"};
  std::shared_ptr<Job> job;
  if (grpc::Status s = ctx.jobs.Find(request.job(), &job, /*episodes=*/true); !s.ok()) return s;
  proto::JobEvent first = ctx.jobs.Snapshot(job);
  std::string reader;
  if (grpc::Status s = AuthorizeRead(ctx, context, &first.job(), &reader); !s.ok()) return s;
  // The first event tells the job as it stands; then every episode this server has seen finish
  // (the earlier ones at once, each with the counts after it), then the last event.
  size_t cursor = 0;
  Redact(ctx.areas, &first);
  if (!writer->Write(first)) return grpc::Status::OK;
  for (;;) {
    if (context.IsCancelled()) return {grpc::StatusCode::CANCELLED, "the client went away"};
    std::vector<proto::JobEvent> events;
    const bool ended = ctx.jobs.WaitEvents(job, &cursor, &events, std::chrono::milliseconds(250));
    for (proto::JobEvent& e : events) {
      Redact(ctx.areas, &e);
      if (!writer->Write(e)) return grpc::Status::OK;
    }
    if (ended) return grpc::Status::OK;
  }
}

}  // namespace gnbench
