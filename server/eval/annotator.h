#pragma once
// Ground-truth localisation in the topological map, as the authors' evaluation code decides it.
#include <string>
#include <vector>

#include "server/area/area.h"
#include "server/common/angles.h"

namespace gnbench {

// Which nodes may annotate a robot that stands in a room (office, conferenceRoom, copyRoom,
// pantry, WC).
enum class RoomRule {
  // gnbench's: the nodes whose position lies in the robot's room; when none qualifies, the room's
  // own node (of kind room).
  kExactRoom,
  // The authors' code (SemGraph.get_closest_node): the nodes whose *name starts with* the room's
  // name, so in office_3 also office_30 and office_35_door wherever they are; the heading test is
  // strict (under 36 degrees); when none qualifies, the node named as the room, but only once the
  // robot has been on the plan (NavigationBrain.update_sim_info; see Annotate's room_fallback).
  kNamePrefix,
};

// NodeAnnotator: the node of a pose. The evaluation rule: the nearest node (distance divided by
// node_size; the first in map order on a tie) that has an incoming or outgoing edge whose heading
// is within 36 degrees of the robot's, restricted as the RoomRule says when the robot is in a
// room; in such a room, when no node qualified, the room's node. None (-1) when the robot is in no
// room of the semantic map.
// The dataset rule adds the neighbour rule: the node must equal the previous frame's node or be
// one of its neighbours, else the frame is unlabelled (kUnlabelled) until a valid node appears.
class NodeAnnotator {
 public:
  static constexpr int kNone = -1;
  static constexpr int kUnlabelled = -2;
  static constexpr double kHeadingTolerance = Radians(36.0);

  explicit NodeAnnotator(const Area& area, RoomRule rule = RoomRule::kExactRoom);

  // The evaluation rule. `room_fallback`: whether the room's node may stand in when no node
  // qualified in a room; kExactRoom always allows it, kNamePrefix only when this is true (the
  // authors' code: once the episode has had a node on the plan).
  int Annotate(const Pose2& pose, bool room_fallback = true) const;
  // The dataset rule, given the previous labelled node (kNone for the first frame).
  int AnnotateWithNeighbourRule(const Pose2& pose, int previous, bool room_fallback = true) const;

  // Whether a node has an edge within the heading tolerance of `yaw` (inclusive; strict under
  // kNamePrefix, as the authors' code compares).
  bool HeadingMatches(int node, double yaw) const;
  // The authors' arithmetic (kNamePrefix): the room at a position as their Image2MapTransformer
  // finds it (float32 pixel coordinates rounded half to even), and the yaw their code sees (from
  // the float32 ROS quaternion of a planar rotation by `yaw`).
  const Room* AuthorsRoomAt(double x, double y) const;
  static double AuthorsYaw(double yaw);
  // The semantic room id at a node's position (0 when none).
  int NodeRoom(int node) const { return node_room_[node]; }
  RoomRule rule() const { return rule_; }
  const Area& area() const { return area_; }

 private:
  const Area& area_;
  RoomRule rule_;
  std::vector<std::vector<double>> headings_;  // per node: headings of its edges
  // kNamePrefix: the node positions as SemGraph computes them (float32 pixel times resolution,
  // plus the origin), and the headings of their edges from those positions.
  std::vector<Eigen::Vector2d> authors_world_;
  std::vector<int> node_room_;
  std::vector<std::vector<int>> nodes_in_room_;  // by room id: the candidates the rule keeps
  std::vector<int> fallback_node_;               // by room id: the node standing in, -1 when none

  // Outside rooms every node is a candidate. A grid of buckets over the map lists, per bucket, the
  // kBucketNodes nodes of the least distance (divided by size) any point of the bucket can have,
  // ascending, so that a search there stops at the first node that cannot beat the best found.
  static constexpr double kBucketM = 1.0;
  static constexpr int kBucketNodes = 32;
  struct Candidate {
    float bound;  // at most the distance / size from any point of the bucket
    int node;
  };
  void BuildBuckets();
  // The nearest node matching `yaw` among all nodes (the rule outside rooms).
  int NearestOfAll(const Eigen::Vector2d& p, double yaw) const;
  const Eigen::Vector2d& Position(int node) const;
  double bucket_x0_ = 0, bucket_y0_ = 0;
  int bucket_cols_ = 0, bucket_rows_ = 0;
  std::vector<Candidate> buckets_;  // bucket_rows_ x bucket_cols_ x (up to) kBucketNodes
  std::vector<int> bucket_size_;
};

// Whether a name is a room's in the authors' sense (BehaviorDetector.in_room_by_name): it starts
// with office, conferenceRoom, copyRoom, pantry or WC.
bool InRoomByName(const std::string& name);

// The node sequence of a labelled trajectory and the edge of each frame: frames labelled A until
// the next different node B carry the edge A -> B (the paper's supplement); -1 where there is no
// next node or no such edge.
std::vector<int> EdgesOfNodeSequence(const TopoMap& topo, const std::vector<int>& nodes);

}  // namespace gnbench
