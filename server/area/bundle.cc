// Reading the upstream GraphNav bundle (yaml, png, .mat layers, graph json) into an Area. Over 400
// lines for a reason: every check of the four files and its error message naming the file and
// the item lives here, beside the field it checks (tests/area/area_bad_input_test.cc covers each).
#include "server/area/bundle.h"

#include <matio.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <unordered_map>

#include "server/area/errors.h"
#include "server/area/image_io.h"

namespace gnbench {
namespace fs = std::filesystem;
namespace {

// ---------------------------------------------------------------- yaml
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

// Resolves a file named by the yaml relative to the yaml's folder. Absolute names are used as they
// are, as map_server does.
std::string Beside(const std::string& yaml, const std::string& name) {
  const fs::path p(name);
  if (p.is_absolute()) return p.string();
  return (fs::path(yaml).parent_path() / p).string();
}

// ---------------------------------------------------------------- mat
struct MatCloser {
  void operator()(mat_t* m) const {
    if (m) Mat_Close(m);
  }
};
struct VarFree {
  void operator()(matvar_t* v) const {
    if (v) Mat_VarFree(v);
  }
};

bool IsNumeric(const matvar_t* v) {
  switch (v->class_type) {
    case MAT_C_DOUBLE:
    case MAT_C_SINGLE:
    case MAT_C_INT8:
    case MAT_C_UINT8:
    case MAT_C_INT16:
    case MAT_C_UINT16:
    case MAT_C_INT32:
    case MAT_C_UINT32:
    case MAT_C_INT64:
    case MAT_C_UINT64:
      return v->data != nullptr && !v->isComplex;
    default:
      return false;
  }
}

size_t NumElements(const matvar_t* v) {
  size_t n = 1;
  for (int i = 0; i < v->rank; ++i) n *= v->dims[i];
  return n;
}

double MatAt(const matvar_t* v, size_t i) {
  switch (v->class_type) {
    case MAT_C_DOUBLE:
      return static_cast<const double*>(v->data)[i];
    case MAT_C_SINGLE:
      return static_cast<const float*>(v->data)[i];
    case MAT_C_INT8:
      return static_cast<const int8_t*>(v->data)[i];
    case MAT_C_UINT8:
      return static_cast<const uint8_t*>(v->data)[i];
    case MAT_C_INT16:
      return static_cast<const int16_t*>(v->data)[i];
    case MAT_C_UINT16:
      return static_cast<const uint16_t*>(v->data)[i];
    case MAT_C_INT32:
      return static_cast<const int32_t*>(v->data)[i];
    case MAT_C_UINT32:
      return static_cast<const uint32_t*>(v->data)[i];
    case MAT_C_INT64:
      return static_cast<double>(static_cast<const int64_t*>(v->data)[i]);
    case MAT_C_UINT64:
      return static_cast<double>(static_cast<const uint64_t*>(v->data)[i]);
    default:
      return 0.0;
  }
}

matvar_t* Field(matvar_t* s, const char* name, size_t index, const std::string& file,
                const std::string& where) {
  matvar_t* f = Mat_VarGetStructFieldByName(s, name, index);
  if (!f) throw BundleError(file, where + "." + name, "missing field");
  return f;
}

// Reads an H x W numeric layer (MATLAB stores columns first).
template <typename T, typename Fn>
Grid<T> ReadLayer(matvar_t* area_data, const char* name, int rows, int cols,
                  const std::string& file, Fn convert) {
  matvar_t* v = Field(area_data, name, 0, file, "area_data");
  if (!IsNumeric(v) || v->rank != 2) {
    throw BundleError(file, std::string("area_data.") + name, "must be a real numeric matrix");
  }
  if (static_cast<int>(v->dims[0]) != rows || static_cast<int>(v->dims[1]) != cols) {
    std::ostringstream msg;
    msg << "size " << v->dims[0] << " x " << v->dims[1] << " differs from the png's " << rows
        << " x " << cols;
    throw BundleError(file, std::string("area_data.") + name, msg.str());
  }
  Grid<T> g(rows, cols);
  for (int c = 0; c < cols; ++c) {
    for (int r = 0; r < rows; ++r)
      g.at(r, c) = convert(MatAt(v, static_cast<size_t>(c) * rows + r));
  }
  return g;
}

std::string MatString(const matvar_t* v) {
  if (v->class_type != MAT_C_CHAR || !v->data) return "";
  const size_t n = NumElements(v);
  std::string s;
  if (v->data_type == MAT_T_UINT16 || v->data_type == MAT_T_UTF16) {
    const auto* d = static_cast<const uint16_t*>(v->data);
    for (size_t i = 0; i < n; ++i) s.push_back(static_cast<char>(d[i]));
  } else {
    s.assign(static_cast<const char*>(v->data), n);
  }
  return s;
}

void ReadMat(const std::string& file, Area& area, double yaml_resolution) {
  std::unique_ptr<mat_t, MatCloser> mat(Mat_Open(file.c_str(), MAT_ACC_RDONLY));
  if (!mat) {
    throw BundleError(file, "mat", fs::exists(file) ? "not a readable MAT file" : "file not found");
  }
  std::unique_ptr<matvar_t, VarFree> data(Mat_VarRead(mat.get(), "area_data"));
  if (!data) throw BundleError(file, "area_data", "missing variable");
  if (data->class_type != MAT_C_STRUCT) throw BundleError(file, "area_data", "must be a struct");
  const int rows = area.rows, cols = area.cols;
  area.walls = ReadLayer<uint8_t>(data.get(), "occupancy_grid", rows, cols, file,
                                  [](double v) -> uint8_t { return v == 0.0 ? 1 : 0; });
  area.clutter = ReadLayer<uint8_t>(data.get(), "clutter_grid", rows, cols, file,
                                    [](double v) -> uint8_t { return v == 1.0 ? 1 : 0; });
  area.semantic = ReadLayer<int>(data.get(), "semantic_map", rows, cols, file,
                                 [](double v) { return static_cast<int>(std::lround(v)); });
  matvar_t* res = Field(data.get(), "resolution", 0, file, "area_data");
  if (!IsNumeric(res) || NumElements(res) != 1) {
    throw BundleError(file, "area_data.resolution", "must be a number");
  }
  if (std::abs(MatAt(res, 0) - yaml_resolution) > 1e-9) {
    std::ostringstream msg;
    msg << MatAt(res, 0) << " differs from the yaml's " << yaml_resolution;
    throw BundleError(file, "area_data.resolution", msg.str());
  }
  matvar_t* rooms = Field(data.get(), "rooms", 0, file, "area_data");
  if (rooms->class_type != MAT_C_STRUCT)
    throw BundleError(file, "area_data.rooms", "must be a struct array");
  const size_t n = NumElements(rooms);
  std::set<int> ids;
  for (size_t i = 0; i < n; ++i) {
    const std::string where = "area_data.rooms(" + std::to_string(i + 1) + ")";
    Room room;
    room.name = MatString(Field(rooms, "name", i, file, where));
    if (room.name.empty()) throw BundleError(file, where + ".name", "must be a non-empty string");
    matvar_t* id = Field(rooms, "id", i, file, where);
    if (!IsNumeric(id) || NumElements(id) != 1)
      throw BundleError(file, where + ".id", "must be a number");
    room.id = static_cast<int>(std::lround(MatAt(id, 0)));
    if (room.id <= 0 || !ids.insert(room.id).second) {
      throw BundleError(file, where + ".id",
                        "must be a positive id used once, got " + std::to_string(room.id));
    }
    Field(rooms, "points", i, file, where);
    matvar_t* bb = Field(rooms, "bounding_box", i, file, where);
    if (bb->class_type != MAT_C_STRUCT)
      throw BundleError(file, where + ".bounding_box", "must be a struct");
    matvar_t* ul = Field(bb, "upper_left_px", 0, file, where + ".bounding_box");
    matvar_t* lr = Field(bb, "lower_right_px", 0, file, where + ".bounding_box");
    if (!IsNumeric(ul) || NumElements(ul) != 2 || !IsNumeric(lr) || NumElements(lr) != 2) {
      throw BundleError(file, where + ".bounding_box", "corners must be [row, col] pairs");
    }
    // The .mat holds MATLAB's 1-based (row, col).
    room.bbox_min = {static_cast<int>(std::lround(MatAt(ul, 0))) - 1,
                     static_cast<int>(std::lround(MatAt(ul, 1))) - 1};
    room.bbox_max = {static_cast<int>(std::lround(MatAt(lr, 0))) - 1,
                     static_cast<int>(std::lround(MatAt(lr, 1))) - 1};
    room.prefix = NamePrefix(room.name);
    const auto category = CategoryOfPrefix(room.prefix);
    if (!category)
      throw BundleError(file, where + ".name", "unknown room category of '" + room.name + "'");
    room.category = *category;
    room.enclosed = IsEnclosedRoomPrefix(room.prefix);
    area.rooms.push_back(std::move(room));
  }
}

// ---------------------------------------------------------------- graph json
std::vector<std::string> SplitTags(const std::string& tags) {
  std::istringstream in(tags);
  std::vector<std::string> out;
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

double JsonNumber(const nlohmann::json& a, size_t i, const std::string& file,
                  const std::string& item) {
  if (!a.is_array() || a.size() <= i || !a[i].is_number()) {
    throw BundleError(file, item, "coordinate " + std::to_string(i) + " must be a number");
  }
  return a[i].get<double>();
}

const nlohmann::json& JsonOptions(const nlohmann::json& a, size_t i, const std::string& file,
                                  const std::string& item) {
  if (!a.is_array() || a.size() <= i || !a[i].is_object() || !a[i].contains("tags") ||
      !a[i]["tags"].is_string()) {
    throw BundleError(file, item, "entry lacks its options object with \"tags\"");
  }
  return a[i];
}

void ReadGraph(const std::string& file, const YAML::Node& yaml, const std::string& yaml_file,
               Area& area) {
  std::ifstream in(file);
  if (!in) throw BundleError(file, "graph", "file not found or unreadable");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw BundleError(file, "graph", std::string("JSON parse error: ") + e.what());
  }
  for (const char* key : {"oval", "line", "text"}) {
    if (!j.is_object() || !j.contains(key) || !j[key].is_array()) {
      throw BundleError(file, key, "missing list");
    }
  }
  // Texts by tags: node names and edge labels.
  std::unordered_map<std::string, std::string> text_by_tags;
  for (size_t i = 0; i < j["text"].size(); ++i) {
    const auto& t = j["text"][i];
    const auto& opt = JsonOptions(t, 2, file, "text[" + std::to_string(i) + "]");
    if (!opt.contains("text") || !opt["text"].is_string()) continue;
    text_by_tags.emplace(opt["tags"].get<std::string>(), opt["text"].get<std::string>());
  }
  TopoMap& topo = area.topo;
  std::unordered_map<std::string, int> node_by_tag;
  for (size_t i = 0; i < j["oval"].size(); ++i) {
    const auto& o = j["oval"][i];
    const std::string item = "oval[" + std::to_string(i) + "]";
    const auto& opt = JsonOptions(o, 4, file, item);
    std::string tag;
    for (const auto& t : SplitTags(opt["tags"].get<std::string>())) {
      if (t.rfind("node_", 0) == 0) tag = t;
    }
    if (tag.empty()) throw BundleError(file, item, "tags name no node_K");
    if (node_by_tag.count(tag)) throw BundleError(file, tag, "node tag used twice");
    Node n;
    n.index = static_cast<int>(topo.nodes.size());
    n.tag = tag;
    const double x0 = JsonNumber(o, 0, file, tag), y0 = JsonNumber(o, 1, file, tag);
    const double x1 = JsonNumber(o, 2, file, tag), y1 = JsonNumber(o, 3, file, tag);
    n.pixel = {(x0 + x1) / 2, (y0 + y1) / 2};  // canvas (x, y) = pixel (col, row)
    auto name = text_by_tags.find(tag);
    if (name == text_by_tags.end() || name->second.empty()) {
      throw BundleError(file, tag, "node has no name text");
    }
    n.name = name->second;
    const Pixel p{static_cast<int>(std::lround(n.pixel.y())),
                  static_cast<int>(std::lround(n.pixel.x()))};
    if (!area.InImage(p)) {
      std::ostringstream msg;
      msg << "node '" << n.name << "' at pixel (row " << p.row << ", col " << p.col
          << ") lies outside the " << area.rows << " x " << area.cols << " image";
      throw BundleError(file, tag, msg.str());
    }
    n.world = area.PixelToWorld(n.pixel.y(), n.pixel.x());
    n.prefix = NamePrefix(n.name);
    const auto category = CategoryOfPrefix(n.prefix);
    if (!category)
      throw BundleError(file, tag, "node '" + n.name + "' has an unknown category prefix");
    n.category = *category;
    const NodeNameParts parts = ParseNodeName(n.name);
    n.kind = parts.kind;
    n.direction = parts.direction;
    n.room = parts.room;
    node_by_tag.emplace(tag, n.index);
    topo.nodes.push_back(std::move(n));
  }
  std::set<std::string> names;
  for (const Node& n : topo.nodes) {
    if (!names.insert(n.name).second)
      throw BundleError(file, n.tag, "duplicate node name '" + n.name + "'");
  }
  for (size_t i = 0; i < j["line"].size(); ++i) {
    const auto& l = j["line"][i];
    const std::string item = "line[" + std::to_string(i) + "]";
    const auto& opt = JsonOptions(l, 4, file, item);
    const std::string tags = opt["tags"].get<std::string>();
    const auto parts = SplitTags(tags);
    if (parts.size() != 3 || parts[0].rfind("edge_", 0) != 0) {
      throw BundleError(file, item, "tags '" + tags + "' are not \"edge_J node_A node_B\"");
    }
    Edge e;
    e.index = static_cast<int>(topo.edges.size());
    e.tag = tags;
    for (int k = 0; k < 2; ++k) {
      auto it = node_by_tag.find(parts[1 + k]);
      if (it == node_by_tag.end())
        throw BundleError(file, parts[0], "names no node '" + parts[1 + k] + "'");
      (k == 0 ? e.source : e.target) = it->second;
    }
    auto label = text_by_tags.find(tags);
    if (label == text_by_tags.end())
      throw BundleError(file, parts[0], "edge has no behaviour label");
    e.label = label->second;
    const auto behavior = ParseBehavior(e.label);
    if (!behavior) throw BundleError(file, parts[0], "unknown behaviour label '" + e.label + "'");
    e.behavior = *behavior;
    const Eigen::Vector2d d = topo.nodes[e.target].world - topo.nodes[e.source].world;
    e.heading = std::atan2(d.y(), d.x());
    e.length = d.norm();
    topo.edges.push_back(std::move(e));
  }
  topo.Index();
  // node_sizes: per-node scale of the node distance.
  if (const YAML::Node sizes = yaml["node_sizes"]) {
    if (!sizes.IsMap()) throw BundleError(yaml_file, "node_sizes", "must map node names to sizes");
    for (const auto& kv : sizes) {
      const std::string key = kv.first.as<std::string>();
      double size = 0;
      try {
        size = kv.second.as<double>();
      } catch (const YAML::Exception&) {
        throw BundleError(yaml_file, "node_sizes." + key, "must be a number");
      }
      if (!(size > 0) || !std::isfinite(size)) {
        throw BundleError(yaml_file, "node_sizes." + key, "must be positive");
      }
      const int n = topo.FindNode(key);
      if (n < 0) {
        area.warnings.push_back(yaml_file + ": node_sizes." + key + ": names no node; ignored");
        continue;
      }
      topo.nodes[n].size = size;
    }
  }
}

// The graph's nodes named as rooms become those rooms' nodes.
void LinkRoomsAndNodes(Area& area) {
  for (Node& n : area.topo.nodes) {
    if (const Room* r = area.FindRoom(n.room)) n.room_id = r->id;
  }
  for (Room& room : area.rooms) {
    room.node = -1;
    const int n = area.topo.FindNode(room.name);
    if (n >= 0 && area.topo.nodes[n].kind == NodeKind::kRoom) room.node = n;
  }
}

}  // namespace

void ReadGraphFile(Area& area, const std::string& graph_json, NodeSizes sizes) {
  area.topo = TopoMap{};
  YAML::Node yaml;
  if (sizes == NodeSizes::kFromYaml) ReadYaml(area.yaml_path, yaml, false);
  ReadGraph(graph_json, yaml, area.yaml_path, area);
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
