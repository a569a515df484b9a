#pragma once
// Ground-truth localisation in the topological map, as the authors' evaluation code decides it.
#include <vector>

#include "server/area/area.h"

namespace gnbench {

// NodeAnnotator: the node of a pose. The evaluation rule (the default): the nearest node (distance
// divided by node_size) that has an incoming or outgoing edge whose heading is within 36 degrees
// of the robot's, restricted to nodes inside the robot's room when the robot is in a room
// (office, conferenceRoom, copyRoom, pantry, WC); in such a room, when no node qualified, the
// room's own node. None (-1) when the robot is in no room of the semantic map.
// The dataset rule adds the neighbour rule: the node must equal the previous frame's node or be
// one of its neighbours, else the frame is unlabelled (kUnlabelled) until a valid node appears.
class NodeAnnotator {
 public:
  static constexpr int kNone = -1;
  static constexpr int kUnlabelled = -2;
  static constexpr double kHeadingTolerance = 36.0 * 3.14159265358979323846 / 180.0;

  explicit NodeAnnotator(const Area& area);

  // The evaluation rule.
  int Annotate(const Pose2& pose) const;
  // The dataset rule, given the previous labelled node (kNone for the first frame).
  int AnnotateWithNeighbourRule(const Pose2& pose, int previous) const;

  // Whether a node has an edge within the heading tolerance of `yaw`.
  bool HeadingMatches(int node, double yaw) const;
  // The semantic room id at a node's position (0 when none).
  int NodeRoom(int node) const { return node_room_[node]; }
  const Area& area() const { return area_; }

 private:
  const Area& area_;
  std::vector<std::vector<double>> headings_;  // per node: headings of its edges
  std::vector<int> node_room_;
  std::vector<std::vector<int>> nodes_in_room_;  // by room id
};

// The node sequence of a labelled trajectory and the edge of each frame: frames labelled A until
// the next different node B carry the edge A -> B (the paper's supplement); -1 where there is no
// next node or no such edge.
std::vector<int> EdgesOfNodeSequence(const TopoMap& topo, const std::vector<int>& nodes);

}  // namespace gnbench
