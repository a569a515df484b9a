#include "server/eval/annotator.h"

#include <cmath>
#include <limits>

#include "server/area/tasks.h"
#include "server/common/angles.h"

namespace gnbench {

bool InRoomByName(const std::string& name) {
  for (const char* type : {"office", "conferenceRoom", "copyRoom", "pantry", "WC"}) {
    if (name.rfind(type, 0) == 0) return true;
  }
  return false;
}

NodeAnnotator::NodeAnnotator(const Area& area, RoomRule rule) : area_(area), rule_(rule) {
  const TopoMap& t = area.topo;
  if (rule == RoomRule::kNamePrefix) {
    // SemGraph.parse_graph: (col, rows - 1 - row) as float32, times the resolution in float32,
    // plus the origin in double.
    const float res = static_cast<float>(area.meta.resolution);
    for (const Node& n : t.nodes) {
      const float col = static_cast<float>(n.pixel.x());
      const float up = static_cast<float>((area.rows - 1) - n.pixel.y());
      authors_world_.emplace_back(static_cast<double>(col * res) + area.meta.origin_x,
                                  static_cast<double>(up * res) + area.meta.origin_y);
    }
  }
  headings_.resize(t.nodes.size());
  for (const Edge& e : t.edges) {
    double h = e.heading;
    if (rule == RoomRule::kNamePrefix) {  // SemGraph.compute_angle
      const Eigen::Vector2d d = authors_world_[e.target] - authors_world_[e.source];
      h = std::atan2(d.y(), d.x());
    }
    headings_[e.source].push_back(h);
    headings_[e.target].push_back(h);
  }
  node_room_.resize(t.nodes.size());
  int max_id = 0;
  for (const Room& r : area.rooms) max_id = std::max(max_id, r.id);
  nodes_in_room_.resize(max_id + 1);
  fallback_node_.assign(max_id + 1, -1);
  for (const Node& n : t.nodes) {
    const Room* r = area.RoomAt(n.world);
    node_room_[n.index] = r ? r->id : 0;
    if (r && rule == RoomRule::kExactRoom) nodes_in_room_[r->id].push_back(n.index);
  }
  for (const Room& r : area.rooms) {
    if (rule == RoomRule::kExactRoom) {
      fallback_node_[r.id] = r.node;
      continue;
    }
    for (const Node& n : t.nodes) {
      if (n.name.rfind(r.name, 0) == 0) nodes_in_room_[r.id].push_back(n.index);
    }
    fallback_node_[r.id] = t.FindNode(r.name);
  }
}

bool NodeAnnotator::HeadingMatches(int node, double yaw) const {
  for (double h : headings_[node]) {
    if (rule_ == RoomRule::kNamePrefix) {
      // Node.get_smallest_angle: abs(compute_angle_delta(yaw, edge.angle)) < 0.20 * pi.
      double d = h - yaw;
      if (std::abs(d) > kPi) d += h < 0 ? 2 * kPi : -2 * kPi;
      if (std::abs(d) < 0.20 * kPi) return true;
    } else if (std::abs(WrapAngle(h - yaw)) <= kHeadingTolerance) {
      return true;
    }
  }
  return false;
}

const Room* NodeAnnotator::AuthorsRoomAt(double x, double y) const {
  // Image2MapTransformer.map2pixel on the float32 position: (position - origin) as float32,
  // divided by the resolution in float32, the row counted from the bottom, np.rint (half to even).
  const float px = static_cast<float>(static_cast<float>(x) - area_.meta.origin_x);
  const float py = static_cast<float>(static_cast<float>(y) - area_.meta.origin_y);
  const float res = static_cast<float>(area_.meta.resolution);
  const float col = px / res;
  const float row = static_cast<float>(area_.rows) - py / res - 1.0f;
  const Pixel p{static_cast<int>(std::nearbyint(row)), static_cast<int>(std::nearbyint(col))};
  if (!area_.InImage(p)) return nullptr;
  return area_.RoomById(area_.semantic.at(p.row, p.col));
}

double NodeAnnotator::AuthorsYaw(double yaw) {
  // tf.transformations.euler_from_quaternion of the float32 quaternion (0, 0, z, w).
  const double z = static_cast<float>(std::sin(yaw / 2)), w = static_cast<float>(std::cos(yaw / 2));
  const double nq = z * z + w * w;
  const double s = std::sqrt(2.0 / nq);
  const double zs = z * s, ws = w * s;
  return std::atan2(zs * ws, 1.0 - zs * zs);
}

int NodeAnnotator::Annotate(const Pose2& pose, bool room_fallback) const {
  const bool authors = rule_ == RoomRule::kNamePrefix;
  // The authors' odometry holds the position as float32 (BehaviorExecutor.odom_cb).
  const Eigen::Vector2d p =
      authors ? Eigen::Vector2d(static_cast<float>(pose.x), static_cast<float>(pose.y))
              : Eigen::Vector2d(pose.x, pose.y);
  const Room* room = authors ? AuthorsRoomAt(pose.x, pose.y) : area_.RoomAt(p);
  if (!room) return kNone;
  const double yaw = authors ? AuthorsYaw(pose.yaw) : pose.yaw;
  const TopoMap& t = area_.topo;
  int best = kNone;
  double best_d = std::numeric_limits<double>::infinity();
  auto consider = [&](int n) {
    if (!HeadingMatches(n, yaw)) return;
    const Eigen::Vector2d& at = authors ? authors_world_[n] : t.nodes[n].world;
    const double d = (at - p).norm() / t.nodes[n].size;
    if (d < best_d) {
      best_d = d;
      best = n;
    }
  };
  const bool in_room = rule_ == RoomRule::kNamePrefix ? InRoomByName(room->name) : room->enclosed;
  if (!in_room) {
    for (int n = 0; n < static_cast<int>(t.nodes.size()); ++n) consider(n);
    return best;
  }
  for (int n : nodes_in_room_[room->id]) consider(n);
  if (rule_ == RoomRule::kExactRoom) {
    return best == kNone ? fallback_node_[room->id] : best;  // the room's node, or none
  }
  // The authors' fallback also replaces a node whose name is no room's; the prefix rule keeps only
  // nodes named after the room, so that happens only when no node qualified.
  if (room_fallback && (best == kNone || !InRoomByName(t.nodes[best].name)) &&
      fallback_node_[room->id] >= 0) {
    best = fallback_node_[room->id];
  }
  return best;
}

int NodeAnnotator::AnnotateWithNeighbourRule(const Pose2& pose, int previous,
                                             bool room_fallback) const {
  const int n = Annotate(pose, room_fallback);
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
