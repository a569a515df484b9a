#include "server/eval/annotator.h"

#include <cmath>
#include <limits>

#include "server/area/tasks.h"

namespace gnbench {

NodeAnnotator::NodeAnnotator(const Area& area) : area_(area) {
  const TopoMap& t = area.topo;
  headings_.resize(t.nodes.size());
  for (const Edge& e : t.edges) {
    headings_[e.source].push_back(e.heading);
    headings_[e.target].push_back(e.heading);
  }
  node_room_.resize(t.nodes.size());
  int max_id = 0;
  for (const Room& r : area.rooms) max_id = std::max(max_id, r.id);
  nodes_in_room_.resize(max_id + 1);
  for (const Node& n : t.nodes) {
    const Room* r = area.RoomAt(n.world);
    node_room_[n.index] = r ? r->id : 0;
    if (r) nodes_in_room_[r->id].push_back(n.index);
  }
}

bool NodeAnnotator::HeadingMatches(int node, double yaw) const {
  for (double h : headings_[node]) {
    if (std::abs(WrapAngle(h - yaw)) <= kHeadingTolerance) return true;
  }
  return false;
}

int NodeAnnotator::Annotate(const Pose2& pose) const {
  const Eigen::Vector2d p(pose.x, pose.y);
  const Room* room = area_.RoomAt(p);
  if (!room) return kNone;
  const TopoMap& t = area_.topo;
  int best = kNone;
  double best_d = std::numeric_limits<double>::infinity();
  auto consider = [&](int n) {
    if (!HeadingMatches(n, pose.yaw)) return;
    const double d = (t.nodes[n].world - p).norm() / t.nodes[n].size;
    if (d < best_d) {
      best_d = d;
      best = n;
    }
  };
  if (room->enclosed) {
    for (int n : nodes_in_room_[room->id]) consider(n);
    if (best == kNone && room->node >= 0) best = room->node;
  } else {
    for (int n = 0; n < static_cast<int>(t.nodes.size()); ++n) consider(n);
  }
  return best;
}

int NodeAnnotator::AnnotateWithNeighbourRule(const Pose2& pose, int previous) const {
  const int n = Annotate(pose);
  if (n < 0 || previous < 0 || n == previous) return n;
  const TopoMap& t = area_.topo;
  if (t.FindEdge(previous, n) >= 0 || t.FindEdge(n, previous) >= 0) return n;
  return kUnlabelled;
}

std::vector<int> EdgesOfNodeSequence(const TopoMap& topo, const std::vector<int>& nodes) {
  std::vector<int> edges(nodes.size(), -1);
  // Labelled frames in order; a block is a run of equal labels among them.
  std::vector<size_t> labelled;
  for (size_t i = 0; i < nodes.size(); ++i) {
    if (nodes[i] >= 0) labelled.push_back(i);
  }
  size_t b = 0;
  while (b < labelled.size()) {
    size_t e = b;
    while (e + 1 < labelled.size() && nodes[labelled[e + 1]] == nodes[labelled[b]]) ++e;
    if (e + 1 < labelled.size()) {
      const int edge = topo.FindEdge(nodes[labelled[b]], nodes[labelled[e + 1]]);
      for (size_t k = b; k <= e; ++k) edges[labelled[k]] = edge;
    }
    b = e + 1;
  }
  return edges;
}

}  // namespace gnbench
