// The bundle's graph json (the authors' Tk canvas: ovals, lines and texts) as a TopoMap.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <unordered_map>

#include "server/area/bundle_readers.h"
#include "server/area/errors.h"

namespace gnbench::bundle {
namespace {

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

nlohmann::json ParseGraph(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw BundleError(file, "graph", "file not found or unreadable");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw BundleError(file, "graph", std::string("JSON parse error: ") + e.what());
  }
  return j;
}

// Texts by tags: node names and edge labels.
std::unordered_map<std::string, std::string> TextsByTags(const nlohmann::json& j,
                                                         const std::string& file) {
  std::unordered_map<std::string, std::string> text_by_tags;
  for (size_t i = 0; i < j["text"].size(); ++i) {
    const auto& t = j["text"][i];
    const auto& opt = JsonOptions(t, 2, file, "text[" + std::to_string(i) + "]");
    if (!opt.contains("text") || !opt["text"].is_string()) continue;
    text_by_tags.emplace(opt["tags"].get<std::string>(), opt["text"].get<std::string>());
  }
  return text_by_tags;
}

// The node of oval `o`, the index-th.
Node ReadNode(const nlohmann::json& o, int index, const std::string& file,
              const std::unordered_map<std::string, std::string>& text_by_tags,
              const std::unordered_map<std::string, int>& node_by_tag, const Area& area) {
  const std::string item = "oval[" + std::to_string(index) + "]";
  const auto& opt = JsonOptions(o, 4, file, item);
  std::string tag;
  for (const auto& t : SplitTags(opt["tags"].get<std::string>())) {
    if (t.rfind("node_", 0) == 0) tag = t;
  }
  if (tag.empty()) throw BundleError(file, item, "tags name no node_K");
  if (node_by_tag.count(tag)) throw BundleError(file, tag, "node tag used twice");
  Node n;
  n.index = index;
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
  return n;
}

// The edge of line `l`, the index-th, between nodes named by their tags.
Edge ReadEdge(const nlohmann::json& l, int index, const std::string& file,
              const std::unordered_map<std::string, std::string>& text_by_tags,
              const std::unordered_map<std::string, int>& node_by_tag,
              const std::vector<Node>& nodes) {
  const std::string item = "line[" + std::to_string(index) + "]";
  const auto& opt = JsonOptions(l, 4, file, item);
  const std::string tags = opt["tags"].get<std::string>();
  const auto parts = SplitTags(tags);
  if (parts.size() != 3 || parts[0].rfind("edge_", 0) != 0) {
    throw BundleError(file, item, "tags '" + tags + "' are not \"edge_J node_A node_B\"");
  }
  Edge e;
  e.index = index;
  e.tag = tags;
  for (int k = 0; k < 2; ++k) {
    auto it = node_by_tag.find(parts[1 + k]);
    if (it == node_by_tag.end())
      throw BundleError(file, parts[0], "names no node '" + parts[1 + k] + "'");
    (k == 0 ? e.source : e.target) = it->second;
  }
  auto label = text_by_tags.find(tags);
  if (label == text_by_tags.end()) throw BundleError(file, parts[0], "edge has no behaviour label");
  e.label = label->second;
  const auto behavior = ParseBehavior(e.label);
  if (!behavior) throw BundleError(file, parts[0], "unknown behaviour label '" + e.label + "'");
  e.behavior = *behavior;
  const Eigen::Vector2d d = nodes[e.target].world - nodes[e.source].world;
  e.heading = std::atan2(d.y(), d.x());
  e.length = d.norm();
  return e;
}

// node_sizes: per-node scale of the node distance.
void ReadNodeSizes(const YAML::Node& yaml, const std::string& yaml_file, Area& area) {
  TopoMap& topo = area.topo;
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

}  // namespace

void ReadGraph(const std::string& file, const YAML::Node& yaml, const std::string& yaml_file,
               Area& area) {
  ReadGraphJson(ParseGraph(file), file, yaml, yaml_file, area);
}

void ReadGraphJson(const nlohmann::json& j, const std::string& file, const YAML::Node& yaml,
                   const std::string& yaml_file, Area& area) {
  for (const char* key : {"oval", "line", "text"}) {
    if (!j.is_object() || !j.contains(key) || !j[key].is_array()) {
      throw BundleError(file, key, "missing list");
    }
  }
  const std::unordered_map<std::string, std::string> text_by_tags = TextsByTags(j, file);
  TopoMap& topo = area.topo;
  std::unordered_map<std::string, int> node_by_tag;
  for (size_t i = 0; i < j["oval"].size(); ++i) {
    Node n = ReadNode(j["oval"][i], static_cast<int>(topo.nodes.size()), file, text_by_tags,
                      node_by_tag, area);
    node_by_tag.emplace(n.tag, n.index);
    topo.nodes.push_back(std::move(n));
  }
  std::set<std::string> names;
  for (const Node& n : topo.nodes) {
    if (!names.insert(n.name).second)
      throw BundleError(file, n.tag, "duplicate node name '" + n.name + "'");
  }
  for (size_t i = 0; i < j["line"].size(); ++i) {
    topo.edges.push_back(ReadEdge(j["line"][i], static_cast<int>(topo.edges.size()), file,
                                  text_by_tags, node_by_tag, topo.nodes));
  }
  topo.Index();
  ReadNodeSizes(yaml, yaml_file, area);
}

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

}  // namespace gnbench::bundle
