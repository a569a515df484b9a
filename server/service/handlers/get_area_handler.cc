#include "server/service/handlers/get_area_handler.h"

#include "server/area/area_proto.h"
#include "server/area/draw.h"
#include "server/jobs/quote.h"

namespace gnbench {

proto::AreaInfo TopologyOnly(const proto::AreaInfo& full) {
  proto::AreaInfo out;
  out.set_name(full.name());
  for (const proto::Node& n : full.topo_map().nodes()) {
    proto::Node* m = out.mutable_topo_map()->add_nodes();
    m->set_name(n.name());
    m->set_category(n.category());
    m->set_kind(n.kind());
    m->set_room(n.room());
    m->set_size(n.size());
    m->set_direction(n.direction());
  }
  for (const proto::Edge& e : full.topo_map().edges()) {
    proto::Edge* f = out.mutable_topo_map()->add_edges();
    f->set_source(e.source());
    f->set_target(e.target());
    f->set_behavior(e.behavior());
    f->set_label(e.label());
  }
  return out;
}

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
  if (areas.IsHidden(request.name())) {
    // What a GraphNav agent is given of a hidden area, and nothing metric.
    if (request.include_map_png()) {
      return {grpc::StatusCode::PERMISSION_DENIED,
              "include_map_png: '" + request.name() + "' is a hidden area: no map picture"};
    }
    *response->mutable_area() = TopologyOnly(ToProto(*area));
    return grpc::Status::OK;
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
