#pragma once
// The Benchmark service: each RPC delegates to its handler (server/service/handlers/).
#include "proto/gnbench.grpc.pb.h"
#include "server/service/service_context.h"

namespace gnbench {

class BenchmarkService final : public proto::Benchmark::Service {
 public:
  explicit BenchmarkService(const ServiceContext& ctx) : ctx_(ctx) {}
  grpc::Status Submit(grpc::ServerContext* context, const proto::SubmitRequest* request,
                      proto::SubmitResponse* response) override;
  grpc::Status Watch(grpc::ServerContext* context, const proto::WatchRequest* request,
                     grpc::ServerWriter<proto::JobEvent>* writer) override;
  grpc::Status GetReport(grpc::ServerContext* context, const proto::ReportRequest* request,
                         proto::JobReport* response) override;
  grpc::Status Cancel(grpc::ServerContext* context, const proto::CancelRequest* request,
                      proto::CancelResponse* response) override;
  grpc::Status ListJobs(grpc::ServerContext* context, const proto::ListJobsRequest* request,
                        proto::ListJobsResponse* response) override;
  grpc::Status GetFilm(grpc::ServerContext* context, const proto::FilmRequest* request,
                       grpc::ServerWriter<proto::FilmChunk>* writer) override;

 private:
  ServiceContext ctx_;
};

class RemoteAgentService final : public proto::RemoteAgent::Service {
 public:
  explicit RemoteAgentService(const ServiceContext& ctx) : ctx_(ctx) {}
  grpc::Status Run(
      grpc::ServerContext* context,
      grpc::ServerReaderWriter<proto::ServerMessage, proto::AgentMessage>* stream) override;

 private:
  ServiceContext ctx_;
};

}  // namespace gnbench
