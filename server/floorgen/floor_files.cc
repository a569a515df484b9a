// The floor generator: the bundle's files and its tasks.
#include "server/floorgen/floor_builder.h"

namespace gnbench::floorgen {

FloorResult FloorBuilder::Write(const std::string& out_dir) {
  Layout();
  Rooms();
  Raster();
  Furnish();
  return Files(out_dir);
}

FloorResult FloorBuilder::Files(const std::string& out_dir) {
  FloorResult result;
  result.name = options_.name.empty() ? "floor_" + std::to_string(seed_) : options_.name;
  result.layout = layout_;
  fs::create_directories(out_dir);
  const fs::path dir(out_dir);
  const std::string stem = result.name;
  WritePngGray((dir / (stem + ".png")).string(), png_);
  Grid<uint8_t> occupancy(png_.rows, png_.cols, 254);
  for (size_t i = 0; i < walls_.data.size(); ++i) {
    if (walls_.data[i]) occupancy.data[i] = 0;
  }
  Grid<int> semantic(png_.rows, png_.cols, 0);
  for (size_t i = 0; i < region_.data.size(); ++i) {
    if (region_.data[i] >= 0 && !walls_.data[i]) semantic.data[i] = region_.data[i] + 1;
  }
  std::vector<MatRoom> rooms;
  for (size_t i = 0; i < regions_.size(); ++i) {
    rooms.push_back({regions_[i].name, static_cast<int>(i) + 1});
    result.rooms += !regions_[i].corridor;
  }
  WriteAreaMat((dir / (stem + ".mat")).string(), occupancy, clutter_, semantic, rooms, kRes,
               "MATLAB 5.0 MAT-file, written by gnbench-make-floor");
  const std::string graph = stem + "_graph_auto.json";
  const std::string yaml = (dir / (stem + ".yaml")).string();
  {
    std::ofstream y(yaml);
    y << GeneratedBundleYaml(stem);
    if (!y) throw std::runtime_error(yaml + ": cannot write the file");
  }
  {
    const Area layers = LoadArea(yaml, GraphLoad::kSkip);
    const TopoBuildResult built = BuildTopoMap(layers, FloorTopoOptions());
    std::ofstream g(dir / graph);
    g << built.graph.dump() << "\n";
    if (!g) throw std::runtime_error((dir / graph).string() + ": cannot write the file");
    g.close();
    WriteAreaYaml(layers, yaml, (dir / graph).string());
  }
  const Area area = LoadArea(yaml);
  result.yaml_path = yaml;
  WriteTasks(area, (dir / (stem + "_tasks.json")).string(), result);
  return result;
}

void FloorBuilder::WriteTasks(const Area& area, const std::string& path, FloorResult& result) {
  std::vector<const Room*> rooms;
  for (const Room& r : area.rooms) {
    if (r.node >= 0 && r.enclosed) rooms.push_back(&r);
  }
  nlohmann::ordered_json tasks;
  tasks["area"] = result.name;
  tasks["pixel_order"] = "row,col";
  tasks["tasks"] = nlohmann::json::array();
  auto cell_in = [&](const Room& room, double min_door_m) {
    std::vector<Pixel> cells;
    const Node& node = area.topo.nodes[room.node];
    for (int r = room.bbox_min.row; r <= room.bbox_max.row; ++r) {
      for (int c = room.bbox_min.col; c <= room.bbox_max.col; ++c) {
        if (area.semantic.at(r, c) != room.id || area.clearance.at(r, c) < 0.3) continue;
        const Eigen::Vector2d w = area.PixelToWorld(r, c);
        bool far = true;
        for (int e : area.topo.out_edges[node.index]) {
          const Node& door = area.topo.nodes[area.topo.edges[e].target];
          far = far && (door.world - w).norm() >= min_door_m;
        }
        if (far) cells.push_back({r, c});
      }
    }
    if (cells.empty()) return area.WorldToPixel(node.world);
    return cells[rng_.Int(0, static_cast<int>(cells.size()) - 1)];
  };
  for (int k = 0; k < options_.tasks * 4 && result.tasks < options_.tasks && rooms.size() >= 2;
       ++k) {
    const int a = rng_.Int(0, static_cast<int>(rooms.size()) - 1);
    int b = rng_.Int(0, static_cast<int>(rooms.size()) - 2);
    if (b >= a) ++b;
    AuthorTask t;
    t.start_room = rooms[a]->name;
    t.end_room = rooms[b]->name;
    t.start_px = cell_in(*rooms[a], 1.2);
    t.end_px = cell_in(*rooms[b], 0.0);
    const ConvertedTask c = ConvertAuthorTask(area, t);
    if (!c.plan || c.plan->edges.empty()) continue;
    const double heading =
        area.topo.edges[c.plan->edges[0]].heading + Radians(rng_.Uniform(-20.0, 20.0));
    tasks["tasks"].push_back({{"start_room", t.start_room},
                              {"end_room", t.end_room},
                              {"start_px", {t.start_px.row, t.start_px.col}},
                              {"end_px", {t.end_px.row, t.end_px.col}},
                              {"start_orientation", WrapAngle(heading)}});
    ++result.tasks;
  }
  std::ofstream f(path);
  f << tasks.dump(1) << "\n";
  if (!f) throw std::runtime_error(path + ": cannot write the file");
}

}  // namespace gnbench::floorgen
