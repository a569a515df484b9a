#include "server/eval/annotator.h"

#include <algorithm>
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
  BuildBuckets();
}

const Eigen::Vector2d& NodeAnnotator::Position(int node) const {
  return rule_ == RoomRule::kNamePrefix ? authors_world_[node] : area_.topo.nodes[node].world;
}

void NodeAnnotator::BuildBuckets() {
  const TopoMap& t = area_.topo;
  const double res = area_.meta.resolution;
  bucket_x0_ = area_.meta.origin_x - res;
  bucket_y0_ = area_.meta.origin_y - res;
  bucket_cols_ = static_cast<int>(std::ceil((area_.cols + 2) * res / kBucketM));
  bucket_rows_ = static_cast<int>(std::ceil((area_.rows + 2) * res / kBucketM));
  const size_t count = static_cast<size_t>(bucket_cols_) * bucket_rows_;
  if (t.nodes.empty() || count > 100000) return;  // no index: every query scans
  buckets_.resize(count * kBucketNodes);
  bucket_size_.assign(count, 0);
  std::vector<Candidate> all(t.nodes.size());
  for (int by = 0; by < bucket_rows_; ++by) {
    for (int bx = 0; bx < bucket_cols_; ++bx) {
      // The bucket's rectangle, widened by a micrometre against rounding at its edges.
      const double x0 = bucket_x0_ + bx * kBucketM - 1e-6, x1 = x0 + kBucketM + 2e-6;
      const double y0 = bucket_y0_ + by * kBucketM - 1e-6, y1 = y0 + kBucketM + 2e-6;
      for (int n = 0; n < static_cast<int>(t.nodes.size()); ++n) {
        const Eigen::Vector2d& q = Position(n);
        const double dx = std::max({x0 - q.x(), 0.0, q.x() - x1});
        const double dy = std::max({y0 - q.y(), 0.0, q.y() - y1});
        // Rounded down by a millionth: a bound, never above the exact quotient.
        all[n] = {static_cast<float>(std::hypot(dx, dy) / t.nodes[n].size * (1 - 1e-6)), n};
      }
      const int keep = std::min<int>(kBucketNodes, static_cast<int>(all.size()));
      std::partial_sort(all.begin(), all.begin() + keep, all.end(),
                        [](const Candidate& a, const Candidate& b) {
                          return a.bound < b.bound || (a.bound == b.bound && a.node < b.node);
                        });
      const size_t b = static_cast<size_t>(by) * bucket_cols_ + bx;
      std::copy(all.begin(), all.begin() + keep, buckets_.begin() + b * kBucketNodes);
      bucket_size_[b] = keep;
    }
  }
}

int NodeAnnotator::NearestOfAll(const Eigen::Vector2d& p, double yaw) const {
  const TopoMap& t = area_.topo;
  int best = kNone;
  double best_d = std::numeric_limits<double>::infinity();
  // The nearest matching node, the first in map order on a tie (whatever the order visited). The
  // distance is tested first: the heading test (the costlier) runs only for a node that would win.
  auto consider = [&](int n) {
    const double d = (Position(n) - p).norm() / t.nodes[n].size;
    if ((d < best_d || (d == best_d && n < best)) && HeadingMatches(n, yaw)) {
      best_d = d;
      best = n;
    }
  };
  const double fx = std::floor((p.x() - bucket_x0_) / kBucketM);
  const double fy = std::floor((p.y() - bucket_y0_) / kBucketM);
  if (!buckets_.empty() && fx >= 0 && fy >= 0 && fx < bucket_cols_ && fy < bucket_rows_) {
    const size_t b = static_cast<size_t>(fy) * bucket_cols_ + static_cast<size_t>(fx);
    const Candidate* c = &buckets_[b * kBucketNodes];
    for (int k = 0; k < bucket_size_[b]; ++k) {
      // Every node after this one is at least as far: none can win.
      if (c[k].bound > best_d * (1 + 1e-9)) return best;
      consider(c[k].node);
    }
    if (bucket_size_[b] == static_cast<int>(t.nodes.size())) return best;
  }
  // No index here, or the listed nodes did not settle it: all of them (a node seen twice gives
  // the same answer).
  for (int n = 0; n < static_cast<int>(t.nodes.size()); ++n) {
    const double bound = best_d * t.nodes[n].size;
    // Passed over before the square root and the division: a squared distance above
    // (best_d * size)^2 by more than rounding (1e-9 relative) cannot win.
    if ((Position(n) - p).squaredNorm() > bound * bound * (1 + 1e-9)) continue;
    consider(n);
  }
  return best;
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
  const bool in_room = rule_ == RoomRule::kNamePrefix ? InRoomByName(room->name) : room->enclosed;
  if (!in_room) return NearestOfAll(p, yaw);
  int best = kNone;
  double best_d = std::numeric_limits<double>::infinity();
  // The nearest matching node, the first in map order on a tie.
  auto consider = [&](int n) {
    const double d = (Position(n) - p).norm() / t.nodes[n].size;
    if (d < best_d && HeadingMatches(n, yaw)) {
      best_d = d;
      best = n;
    }
  };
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
