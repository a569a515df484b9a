#pragma once
// The Areas service: each RPC delegates to its handler (server/service/handlers/).
#include "proto/gnbench.grpc.pb.h"
#include "server/service/area_registry.h"

namespace gnbench {

class AreasService final : public proto::Areas::Service {
 public:
  explicit AreasService(const AreaRegistry& areas) : areas_(areas) {}
  grpc::Status ListAreas(grpc::ServerContext*, const proto::ListAreasRequest* request,
                         proto::ListAreasResponse* response) override;
  grpc::Status GetArea(grpc::ServerContext*, const proto::GetAreaRequest* request,
                       proto::GetAreaResponse* response) override;
  grpc::Status RenderDepth(grpc::ServerContext*, const proto::RenderDepthRequest* request,
                           proto::DepthImage* response) override;

 private:
  const AreaRegistry& areas_;
};

}  // namespace gnbench
