#include "server/service/handlers/list_areas_handler.h"

namespace gnbench {

grpc::Status HandleListAreas(const AreaRegistry& areas, const proto::ListAreasRequest&,
                             proto::ListAreasResponse* response) {
  for (const std::string& name : areas.Names()) {
    const Area* a = areas.Find(name);
    proto::AreaSummary* s = response->add_areas();
    s->set_name(name);
    s->set_nodes(static_cast<int>(a->topo.nodes.size()));
    s->set_edges(static_cast<int>(a->topo.edges.size()));
    s->set_rooms(static_cast<int>(a->rooms.size()));
    s->set_width_m(a->width_m());
    s->set_height_m(a->height_m());
  }
  response->set_server_version(GNBENCH_VERSION);
  response->set_protocol(GNBENCH_PROTOCOL);
  return grpc::Status::OK;
}

}  // namespace gnbench
