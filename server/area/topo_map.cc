#include "server/area/topo_map.h"

#include <algorithm>
#include <cctype>
#include <regex>

namespace gnbench {

const char* BehaviorName(Behavior b) {
  switch (b) {
    case Behavior::kCorridorFollow:
      return "cf";
    case Behavior::kFindDoor:
      return "fd";
    case Behavior::kTurnLeft:
      return "tl";
    case Behavior::kTurnRight:
      return "tr";
    case Behavior::kStraight:
      return "s";
  }
  return "?";
}

std::optional<Behavior> ParseBehavior(std::string_view label) {
  auto starts = [&](std::string_view p) { return label.substr(0, p.size()) == p; };
  if (starts("cf")) return Behavior::kCorridorFollow;
  if (starts("fd")) return Behavior::kFindDoor;
  if (starts("tl")) return Behavior::kTurnLeft;
  if (starts("tr")) return Behavior::kTurnRight;
  if (label == "s" || starts("s_")) return Behavior::kStraight;
  return std::nullopt;
}

const char* PlaceCategoryName(PlaceCategory c) {
  switch (c) {
    case PlaceCategory::kRoom:
      return "room";
    case PlaceCategory::kHallway:
      return "hallway";
    case PlaceCategory::kOpenSpace:
      return "open space";
  }
  return "?";
}

std::string NamePrefix(std::string_view name) {
  size_t n = 0;
  while (n < name.size() && std::isalpha(static_cast<unsigned char>(name[n]))) ++n;
  return std::string(name.substr(0, n));
}

std::optional<PlaceCategory> CategoryOfPrefix(std::string_view p) {
  static const char* kRooms[] = {"office", "conferenceRoom", "copyRoom", "pantry", "storage",
                                 "WC",     "auditorium"};
  for (const char* r : kRooms) {
    if (p == r) return PlaceCategory::kRoom;
  }
  if (p == "hallway" || p == "lobby") return PlaceCategory::kHallway;
  if (p == "lounge" || p == "openspace") return PlaceCategory::kOpenSpace;
  return std::nullopt;
}

bool IsEnclosedRoomPrefix(std::string_view p) {
  return p == "office" || p == "conferenceRoom" || p == "copyRoom" || p == "pantry" || p == "WC";
}

const char* NodeKindName(NodeKind k) {
  switch (k) {
    case NodeKind::kRoom:
      return "room";
    case NodeKind::kDoor:
      return "door";
    case NodeKind::kCorridor:
      return "corridor";
    case NodeKind::kOther:
      return "other";
  }
  return "?";
}

NodeNameParts ParseNodeName(std::string_view name) {
  // room = letters '_' digits; the rest says the kind. Seen in the published maps:
  // "", "_door", "_door2", "_door-l", "-1l", "_1u" (lounge_1_1u), "u" (office_29u).
  static const std::regex kRoomRe(R"(^([A-Za-z]+_[0-9]+)(.*)$)");
  static const std::regex kDoorRe(R"(^_door([0-9]*)(?:-([udlr]))?$)");
  static const std::regex kCorridorRe(R"(^(?:[-_]([0-9]+))?([udlr])$)");
  NodeNameParts parts;
  const std::string s(name);
  std::smatch m;
  if (!std::regex_match(s, m, kRoomRe)) return parts;
  parts.room = m[1];
  const std::string rest = m[2];
  std::smatch k;
  if (rest.empty()) {
    parts.kind = NodeKind::kRoom;
  } else if (std::regex_match(rest, k, kDoorRe)) {
    parts.kind = NodeKind::kDoor;
    parts.door_index = k[1].length() ? std::stoi(k[1]) : 0;
    parts.direction = k[2].length() ? k[2].str()[0] : 0;
    parts.station = "door" + k[1].str();
  } else if (std::regex_match(rest, k, kCorridorRe)) {
    parts.kind = NodeKind::kCorridor;
    parts.station = k[1];
    parts.direction = k[2].str()[0];
  }
  return parts;
}

char OppositeDirection(char d) {
  switch (d) {
    case 'u':
      return 'd';
    case 'd':
      return 'u';
    case 'l':
      return 'r';
    case 'r':
      return 'l';
    default:
      return 0;
  }
}

std::string PartnerName(std::string_view name) {
  if (name.empty()) return "";
  const char last = name.back();
  const char twin = OppositeDirection(last);
  if (!twin) return "";
  NodeNameParts parts = ParseNodeName(name);
  if (parts.direction != last) return "";
  std::string out(name);
  out.back() = twin;
  return out;
}

int TopoMap::FindNode(std::string_view name) const {
  auto it = by_name_.find(std::string(name));
  return it == by_name_.end() ? -1 : it->second;
}

namespace {
std::string DirectionKey(const NodeNameParts& p, char direction) {
  return p.room + "|" + p.station + "|" + direction;
}
}  // namespace

int TopoMap::Partner(int node) const {
  const NodeNameParts p = ParseNodeName(nodes[node].name);
  const char twin = OppositeDirection(p.direction);
  if (!twin) return -1;
  auto it = by_direction_key_.find(DirectionKey(p, twin));
  return it == by_direction_key_.end() ? -1 : it->second;
}

std::vector<int> TopoMap::Neighbors(int node) const {
  std::vector<int> out;
  for (int e : out_edges[node]) out.push_back(edges[e].target);
  for (int e : in_edges[node]) out.push_back(edges[e].source);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  out.erase(std::remove(out.begin(), out.end(), node), out.end());
  return out;
}

int TopoMap::FindEdge(int source, int target) const {
  for (int e : out_edges[source]) {
    if (edges[e].target == target) return e;
  }
  return -1;
}

int TopoMap::CountBehavior(Behavior b) const {
  return static_cast<int>(
      std::count_if(edges.begin(), edges.end(), [&](const Edge& e) { return e.behavior == b; }));
}

void TopoMap::Index() {
  by_name_.clear();
  by_direction_key_.clear();
  for (const Node& n : nodes) {
    by_name_.emplace(n.name, n.index);
    const NodeNameParts p = ParseNodeName(n.name);
    if (p.direction) by_direction_key_.emplace(DirectionKey(p, p.direction), n.index);
  }
  out_edges.assign(nodes.size(), {});
  in_edges.assign(nodes.size(), {});
  for (const Edge& e : edges) {
    out_edges[e.source].push_back(e.index);
    in_edges[e.target].push_back(e.index);
  }
}

}  // namespace gnbench
