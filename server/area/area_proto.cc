#include "server/area/area_proto.h"

#include <google/protobuf/util/json_util.h>

namespace gnbench {

proto::AreaInfo ToProto(const Area& area) {
  proto::AreaInfo out;
  out.set_name(area.name);
  out.set_resolution(area.resolution());
  out.set_rows(area.rows);
  out.set_cols(area.cols);
  out.set_origin_x(area.meta.origin_x);
  out.set_origin_y(area.meta.origin_y);
  out.set_width_m(area.width_m());
  out.set_height_m(area.height_m());
  for (const Room& r : area.rooms) {
    proto::Room* p = out.add_rooms();
    p->set_id(r.id);
    p->set_name(r.name);
    p->set_category(static_cast<proto::PlaceCategory>(r.category));
    p->set_enclosed(r.enclosed);
    p->set_invalid(r.invalid);
    p->set_cells(r.cells);
    for (const auto& v : r.polygon) {
      p->add_polygon_xy(v.x());
      p->add_polygon_xy(v.y());
    }
  }
  proto::TopoMap* topo = out.mutable_topo_map();
  for (const Node& n : area.topo.nodes) {
    proto::Node* p = topo->add_nodes();
    p->set_name(n.name);
    p->set_x(n.world.x());
    p->set_y(n.world.y());
    p->set_category(static_cast<proto::PlaceCategory>(n.category));
    p->set_kind(static_cast<proto::NodeKind>(n.kind));
    p->set_room(n.room);
    p->set_size(n.size);
    if (n.direction) p->set_direction(std::string(1, n.direction));
  }
  for (const Edge& e : area.topo.edges) {
    proto::Edge* p = topo->add_edges();
    p->set_source(area.topo.nodes[e.source].name);
    p->set_target(area.topo.nodes[e.target].name);
    p->set_behavior(static_cast<proto::Behavior>(e.behavior));
    p->set_label(e.label);
    p->set_heading(e.heading);
    p->set_length(e.length);
  }
  for (const auto& r : area.invalid_rooms) out.add_invalid_rooms(r);
  for (const auto& w : area.warnings) out.add_warnings(w);
  return out;
}

std::string ToJson(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  options.add_whitespace = true;
  std::string out;
  (void)google::protobuf::util::MessageToJsonString(message, &out, options);
  return out;
}

}  // namespace gnbench
