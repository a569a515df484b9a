// Reading the upstream GraphNav bundle (yaml, png, .mat layers, graph json) into an Area: the yaml
// and the whole here, the .mat in bundle_mat.cc, the graph json in bundle_graph.cc.
#include "server/area/bundle.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <unordered_map>

#include "server/area/bundle_readers.h"
#include "server/area/errors.h"
#include "server/area/image_io.h"

namespace gnbench {
namespace fs = std::filesystem;
namespace bundle {
namespace {

template <typename T>
T YamlScalar(const YAML::Node& root, const std::string& key, const std::string& file) {
  const YAML::Node n = root[key];
  if (!n) throw BundleError(file, key, "missing key");
  try {
    return n.as<T>();
  } catch (const YAML::Exception& e) {
    throw BundleError(file, key, "bad value '" + YAML::Dump(n) + "'");
  }
}

}  // namespace

MapYaml ReadYaml(const std::string& file, YAML::Node& root, bool need_graph) {
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw BundleError(file, "yaml", "file not found or unreadable");
  } catch (const YAML::Exception& e) {
    throw BundleError(file, "yaml", std::string("parse error: ") + e.what());
  }
  if (!root.IsMap()) throw BundleError(file, "yaml", "not a mapping of keys");
  MapYaml m;
  m.image = YamlScalar<std::string>(root, "image", file);
  m.resolution = YamlScalar<double>(root, "resolution", file);
  if (!(m.resolution > 0) || !std::isfinite(m.resolution)) {
    throw BundleError(file, "resolution",
                      "must be positive, got " + YAML::Dump(root["resolution"]));
  }
  const YAML::Node origin = root["origin"];
  if (!origin) throw BundleError(file, "origin", "missing key");
  if (!origin.IsSequence() || origin.size() != 3) {
    throw BundleError(file, "origin", "must be a list [x, y, yaw]");
  }
  try {
    m.origin_x = origin[0].as<double>();
    m.origin_y = origin[1].as<double>();
    m.origin_yaw = origin[2].as<double>();
  } catch (const YAML::Exception&) {
    throw BundleError(file, "origin", "values must be numbers");
  }
  if (!std::isfinite(m.origin_x) || !std::isfinite(m.origin_y)) {
    throw BundleError(file, "origin", "values must be finite");
  }
  m.negate = YamlScalar<int>(root, "negate", file);
  m.occupied_thresh = YamlScalar<double>(root, "occupied_thresh", file);
  m.free_thresh = YamlScalar<double>(root, "free_thresh", file);
  if (!(m.free_thresh >= 0 && m.free_thresh <= m.occupied_thresh && m.occupied_thresh <= 1)) {
    throw BundleError(file, "occupied_thresh", "need 0 <= free_thresh <= occupied_thresh <= 1");
  }
  m.mat_file = YamlScalar<std::string>(root, "mat_filepath", file);
  if (root["graph_filepath"] || need_graph) {
    m.graph_file = YamlScalar<std::string>(root, "graph_filepath", file);
  }
  return m;
}

std::string Beside(const std::string& yaml, const std::string& name) {
  const fs::path p(name);
  if (p.is_absolute()) return p.string();
  return (fs::path(yaml).parent_path() / p).string();
}

}  // namespace bundle

using bundle::Beside;
using bundle::LinkRoomsAndNodes;
using bundle::ReadGraph;
using bundle::ReadGraphJson;
using bundle::ReadMat;
using bundle::ReadYaml;

void ReadGraphFile(Area& area, const std::string& graph_json, NodeSizes sizes) {
  area.topo = TopoMap{};
  YAML::Node yaml;
  if (sizes == NodeSizes::kFromYaml) ReadYaml(area.yaml_path, yaml, false);
  ReadGraph(graph_json, yaml, area.yaml_path, area);
  LinkRoomsAndNodes(area);
}

void SetGraph(Area& area, const nlohmann::json& graph, const std::string& label) {
  area.topo = TopoMap{};
  ReadGraphJson(graph, label, YAML::Node{}, area.yaml_path, area);
  LinkRoomsAndNodes(area);
}

void WriteAreaYaml(const Area& area, const std::string& out_yaml, const std::string& graph_json) {
  const fs::path folder = fs::absolute(fs::path(out_yaml)).parent_path();
  auto rel = [&](const std::string& file) {
    return fs::relative(fs::absolute(fs::path(file)), folder).generic_string();
  };
  YAML::Emitter out;
  out.SetDoublePrecision(15);  // the decimals the yaml was written with, not binary noise
  out << YAML::BeginMap;
  out << YAML::Key << "image" << YAML::Value << rel(Beside(area.yaml_path, area.meta.image));
  out << YAML::Key << "resolution" << YAML::Value << area.meta.resolution;
  out << YAML::Key << "origin" << YAML::Value << YAML::Flow << YAML::BeginSeq << area.meta.origin_x
      << area.meta.origin_y << area.meta.origin_yaw << YAML::EndSeq;
  out << YAML::Key << "negate" << YAML::Value << area.meta.negate;
  out << YAML::Key << "occupied_thresh" << YAML::Value << area.meta.occupied_thresh;
  out << YAML::Key << "free_thresh" << YAML::Value << area.meta.free_thresh;
  out << YAML::Key << "mat_filepath" << YAML::Value
      << rel(Beside(area.yaml_path, area.meta.mat_file));
  out << YAML::Key << "graph_filepath" << YAML::Value << rel(graph_json);
  if (!area.invalid_rooms.empty()) {
    out << YAML::Key << "invalid_rooms" << YAML::Value << YAML::BeginSeq;
    for (const std::string& r : area.invalid_rooms) out << r;
    out << YAML::EndSeq;
  }
  out << YAML::EndMap;
  std::ofstream f(out_yaml);
  f << out.c_str() << "\n";
  f.close();
  if (!f) throw BundleError(out_yaml, "yaml", "cannot write the file");
}

std::string GeneratedBundleYaml(const std::string& stem, const std::string& graph_file) {
  std::string y = "image: " + stem + ".png\n" +
                  "resolution: 0.050000\n"
                  "origin: [0.000000, 0.000000, 0.000000]\n"
                  "negate: 0\n"
                  "occupied_thresh: 0.65\n"
                  "free_thresh: 0.196\n"
                  "mat_filepath: " +
                  stem + ".mat\n";
  if (!graph_file.empty()) y += "graph_filepath: " + graph_file + "\n";
  return y;
}

Area LoadArea(const std::string& yaml_path, GraphLoad graph) {
  Area area;
  area.yaml_path = yaml_path;
  area.name = fs::path(yaml_path).stem().string();
  YAML::Node yaml;
  area.meta = ReadYaml(yaml_path, yaml, graph == GraphLoad::kRead);
  area.png = ReadPngGray(Beside(yaml_path, area.meta.image));
  area.rows = area.png.rows;
  area.cols = area.png.cols;
  if (area.rows == 0 || area.cols == 0)
    throw BundleError(Beside(yaml_path, area.meta.image), "image", "empty image");
  area.obstacles = Grid<Cell>(area.rows, area.cols);
  Grid<uint8_t> not_free(area.rows, area.cols);
  for (size_t i = 0; i < area.png.data.size(); ++i) {
    const double v = area.png.data[i];
    const double p = area.meta.negate ? v / 255.0 : (255.0 - v) / 255.0;
    const Cell c = p > area.meta.occupied_thresh ? Cell::kOccupied
                   : p < area.meta.free_thresh   ? Cell::kFree
                                                 : Cell::kUnknown;
    area.obstacles.data[i] = c;
    not_free.data[i] = c != Cell::kFree;
  }
  const Grid<float> cells = DistanceTransform(not_free);
  area.clearance = Grid<float>(area.rows, area.cols);
  for (size_t i = 0; i < cells.data.size(); ++i) {
    area.clearance.data[i] = static_cast<float>(cells.data[i] * area.meta.resolution);
  }
  ReadMat(Beside(yaml_path, area.meta.mat_file), area, area.meta.resolution);
  area.IndexRooms();
  // invalid_rooms
  if (const YAML::Node inv = yaml["invalid_rooms"]) {
    if (!inv.IsSequence())
      throw BundleError(yaml_path, "invalid_rooms", "must be a list of room names");
    for (const auto& r : inv) {
      const std::string name = r.as<std::string>();
      area.invalid_rooms.push_back(name);
      bool found = false;
      for (Room& room : area.rooms) {
        if (room.name == name) room.invalid = found = true;
      }
      if (!found)
        area.warnings.push_back(yaml_path + ": invalid_rooms: '" + name + "' names no room");
    }
  }
  // Room polygons from the semantic map.
  std::unordered_map<int, int> cells_by_id;
  for (int v : area.semantic.data) ++cells_by_id[v];
  for (Room& room : area.rooms) {
    room.cells = cells_by_id[room.id];
    for (const Eigen::Vector2d& corner : TraceOuterBoundary(area.semantic, room.id)) {
      room.polygon.push_back(area.PixelToWorld(corner.x() - 0.5, corner.y() - 0.5));
    }
    double twice_area = 0;
    for (size_t i = 0; i < room.polygon.size(); ++i) {
      const auto& a = room.polygon[i];
      const auto& b = room.polygon[(i + 1) % room.polygon.size()];
      twice_area += a.x() * b.y() - b.x() * a.y();
    }
    if (twice_area < 0) std::reverse(room.polygon.begin(), room.polygon.end());
  }
  if (graph == GraphLoad::kSkip) return area;
  ReadGraph(Beside(yaml_path, area.meta.graph_file), yaml, yaml_path, area);
  LinkRoomsAndNodes(area);
  return area;
}

std::string FindAreaYaml(const std::vector<std::string>& folders, const std::string& name,
                         const std::string& flag) {
  for (const auto& d : folders) {
    const std::filesystem::path p = std::filesystem::path(d) / (name + ".yaml");
    if (std::filesystem::exists(p)) return p.string();
  }
  throw std::invalid_argument(flag + ": unknown area '" + name + "' (no " + name +
                              ".yaml in any --maps folder)");
}

std::vector<std::string> BundleFiles(const Area& area, const std::string& yaml_path) {
  const std::filesystem::path yaml = yaml_path;
  std::set<std::string> files = {yaml.string()};
  for (const std::string& f : {area.meta.image, area.meta.mat_file, area.meta.graph_file}) {
    if (!f.empty()) files.insert((yaml.parent_path() / f).string());
  }
  return {files.begin(), files.end()};
}

}  // namespace gnbench
