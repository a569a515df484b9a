#pragma once
// The topological map of an area: nodes are places, directed edges are behaviours (paper Sec. IV).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace gnbench {

// The paper's five behaviours.
enum class Behavior {
  kCorridorFollow = 0,
  kFindDoor = 1,
  kTurnLeft = 2,
  kTurnRight = 3,
  kStraight = 4
};
inline constexpr int kNumBehaviors = 5;
inline constexpr Behavior kAllBehaviors[kNumBehaviors] = {
    Behavior::kCorridorFollow, Behavior::kFindDoor, Behavior::kTurnLeft, Behavior::kTurnRight,
    Behavior::kStraight};

// "cf", "fd", "tl", "tr", "s".
const char* BehaviorName(Behavior b);
// Maps an edge label to its behaviour by prefix, as the authors do ("s_l" and "s_r" are "s").
std::optional<Behavior> ParseBehavior(std::string_view label);

// Place categories of the GLN's node embeddings, from the name prefix table of the maps README.
enum class PlaceCategory { kRoom = 0, kHallway = 1, kOpenSpace = 2 };
const char* PlaceCategoryName(PlaceCategory c);
// The leading letters of a name: "office" of "office_4_door".
std::string NamePrefix(std::string_view name);
std::optional<PlaceCategory> CategoryOfPrefix(std::string_view prefix);
// "In a room" for localisation: office, conferenceRoom, copyRoom, pantry, WC.
bool IsEnclosedRoomPrefix(std::string_view prefix);

enum class NodeKind { kRoom, kDoor, kCorridor, kOther };
const char* NodeKindName(NodeKind k);

// What a node's name says: "office_4_door2" is door 2 of room office_4; "hallway_4-1l" is a
// corridor node of hallway_4 facing direction 'l' (its pair is "hallway_4-1r").
struct NodeNameParts {
  std::string room;  // "office_4", "hallway_4"; empty when the name has no number
  NodeKind kind = NodeKind::kOther;
  char direction = 0;   // 'u', 'd', 'l', 'r' for directed nodes, else 0
  int door_index = 0;   // N of "_doorN", 0 for "_door"
  std::string station;  // "1" of "hallway_4-1l"; corridor pairs share room and station
};
NodeNameParts ParseNodeName(std::string_view name);
// The name of the opposite-direction twin of a directed node ("-1l" <-> "-1r"), or "".
std::string PartnerName(std::string_view name);
// The direction opposite to 'u', 'd', 'l', 'r'; 0 for anything else.
char OppositeDirection(char d);

struct Node {
  int index = 0;
  std::string name;
  std::string tag;        // "node_K" in the graph json
  Eigen::Vector2d pixel;  // (col, row), canvas coordinates, sub-pixel
  Eigen::Vector2d world;  // metres
  std::string prefix;     // "office"
  PlaceCategory category = PlaceCategory::kRoom;
  double size = 1.0;  // node_sizes of the yaml; distance to a node is divided by it
  std::string room;   // owning room by name ("office_4" for "office_4_door")
  int room_id = 0;    // semantic id of `room` in the .mat, 0 when the .mat has no such room
  NodeKind kind = NodeKind::kOther;
  char direction = 0;
};

struct Edge {
  int index = 0;
  std::string tag;  // "edge_J node_A node_B"
  int source = 0;
  int target = 0;
  Behavior behavior = Behavior::kCorridorFollow;
  std::string label;     // raw label, e.g. "s_l"
  double heading = 0.0;  // atan2 of (target - source) in world coordinates, radians
  double length = 0.0;   // metres
};

class TopoMap {
 public:
  std::vector<Node> nodes;
  std::vector<Edge> edges;
  std::vector<std::vector<int>> out_edges;  // edge indices leaving each node
  std::vector<std::vector<int>> in_edges;   // edge indices entering each node

  // Node index by name, -1 when absent.
  int FindNode(std::string_view name) const;
  // Index of the directed twin of a directed node: same room and station, opposite direction,
  // whatever separator the name uses ("hallway_6_1u" pairs with "hallway_6-1d"); -1 when none.
  int Partner(int node) const;
  // Nodes one edge away in either direction, sorted, without `node` itself.
  std::vector<int> Neighbors(int node) const;
  // Edge from `source` to `target`, -1 when none.
  int FindEdge(int source, int target) const;
  int CountBehavior(Behavior b) const;

  // Rebuilds adjacency and the name index from `nodes` and `edges`.
  void Index();

 private:
  std::unordered_map<std::string, int> by_name_;
  std::unordered_map<std::string, int> by_direction_key_;
};

}  // namespace gnbench
