#include "server/service/handlers/get_area_handler.h"

#include "server/area/area_proto.h"
#include "server/area/draw.h"
#include "server/service/quote.h"

namespace gnbench {

grpc::Status HandleGetArea(const AreaRegistry& areas, const proto::GetAreaRequest& request,
                           proto::GetAreaResponse* response) {
  const Area* area = areas.Find(request.name());
  if (!area)
    return {grpc::StatusCode::INVALID_ARGUMENT, "name: unknown area " + Quote(request.name())};
  const int scale = request.map_scale() == 0 ? 2 : request.map_scale();
  if (scale < 1 || scale > 8) {
    return {grpc::StatusCode::INVALID_ARGUMENT,
            "map_scale: must be in 1..8, got " + std::to_string(scale)};
  }
  *response->mutable_area() = ToProto(*area);
  if (request.include_map_png()) {
    DrawOptions o;
    o.scale = scale;
    response->set_map_png(EncodePngRgb(DrawArea(*area, o)));
  }
  return grpc::Status::OK;
}

}  // namespace gnbench
