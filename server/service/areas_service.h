#pragma once
// The Areas service: each RPC delegates to its handler (server/service/handlers/).
#include "proto/gnbench.grpc.pb.h"
#include "server/jobs/area_registry.h"

namespace gnbench {

class AreasService final : public proto::Areas::Service {
 public:
  AreasService(const AreaRegistry& areas, int max_image_side)
      : areas_(areas), max_image_side_(max_image_side) {}
  grpc::Status ListAreas(grpc::ServerContext*, const proto::ListAreasRequest* request,
                         proto::ListAreasResponse* response) override;
  grpc::Status GetArea(grpc::ServerContext*, const proto::GetAreaRequest* request,
                       proto::GetAreaResponse* response) override;
  grpc::Status RenderDepth(grpc::ServerContext*, const proto::RenderDepthRequest* request,
                           proto::DepthImage* response) override;

 private:
  const AreaRegistry& areas_;
  int max_image_side_;
};

}  // namespace gnbench
