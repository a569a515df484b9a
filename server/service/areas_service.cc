#include "server/service/areas_service.h"

#include "server/service/handlers/get_area_handler.h"
#include "server/service/handlers/list_areas_handler.h"
#include "server/service/handlers/render_depth_handler.h"

namespace gnbench {

grpc::Status AreasService::ListAreas(grpc::ServerContext*, const proto::ListAreasRequest* request,
                                     proto::ListAreasResponse* response) {
  return HandleListAreas(areas_, *request, response);
}

grpc::Status AreasService::GetArea(grpc::ServerContext*, const proto::GetAreaRequest* request,
                                   proto::GetAreaResponse* response) {
  return HandleGetArea(areas_, *request, response);
}

grpc::Status AreasService::RenderDepth(grpc::ServerContext*,
                                       const proto::RenderDepthRequest* request,
                                       proto::DepthImage* response) {
  return HandleRenderDepth(areas_, max_image_side_, *request, response);
}

}  // namespace gnbench
