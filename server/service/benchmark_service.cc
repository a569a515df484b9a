#include "server/service/benchmark_service.h"

#include "server/service/handlers/cancel_handler.h"
#include "server/service/handlers/film_handler.h"
#include "server/service/handlers/list_jobs_handler.h"
#include "server/service/handlers/remote_run_handler.h"
#include "server/service/handlers/report_handler.h"
#include "server/service/handlers/submit_handler.h"
#include "server/service/handlers/watch_handler.h"

namespace gnbench {
namespace {

// Watch's events onto the call's stream.
class StreamSink final : public EventSink {
 public:
  StreamSink(grpc::ServerContext& context, grpc::ServerWriter<proto::JobEvent>* writer)
      : context_(context), writer_(writer) {}
  bool Write(const proto::JobEvent& event) override { return writer_->Write(event); }
  bool Cancelled() override { return context_.IsCancelled(); }

 private:
  grpc::ServerContext& context_;
  grpc::ServerWriter<proto::JobEvent>* writer_;
};

}  // namespace

grpc::Status BenchmarkService::Submit(grpc::ServerContext* context,
                                      const proto::SubmitRequest* request,
                                      proto::SubmitResponse* response) {
  return HandleSubmit(ctx_, CallerOf(*context), *request, response);
}

grpc::Status BenchmarkService::Watch(grpc::ServerContext* context,
                                     const proto::WatchRequest* request,
                                     grpc::ServerWriter<proto::JobEvent>* writer) {
  StreamSink sink(*context, writer);
  return HandleWatch(ctx_, CallerOf(*context), *request, sink);
}

grpc::Status BenchmarkService::GetFilm(grpc::ServerContext* context,
                                       const proto::FilmRequest* request,
                                       grpc::ServerWriter<proto::FilmChunk>* writer) {
  return HandleGetFilm(ctx_, CallerOf(*context), *request,
                       [writer](const proto::FilmChunk& c) { return writer->Write(c); });
}

grpc::Status BenchmarkService::GetReport(grpc::ServerContext* context,
                                         const proto::ReportRequest* request,
                                         proto::JobReport* response) {
  return HandleReport(ctx_, CallerOf(*context), *request, response);
}

grpc::Status BenchmarkService::Cancel(grpc::ServerContext* context,
                                      const proto::CancelRequest* request,
                                      proto::CancelResponse* response) {
  return HandleCancel(ctx_, CallerOf(*context), *request, response);
}

grpc::Status BenchmarkService::ListJobs(grpc::ServerContext* context,
                                        const proto::ListJobsRequest* request,
                                        proto::ListJobsResponse* response) {
  return HandleListJobs(ctx_, CallerOf(*context), *request, response);
}

grpc::Status RemoteAgentService::Run(
    grpc::ServerContext* context,
    grpc::ServerReaderWriter<proto::ServerMessage, proto::AgentMessage>* stream) {
  GrpcAgentStream s(stream, *context);
  return HandleRemoteRun(ctx_, CallerOf(*context), s);
}

}  // namespace gnbench
