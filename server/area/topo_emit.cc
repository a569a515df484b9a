// The topological map builder: stations along the corridors, and the map written as the authors'
// json.
#include "server/area/topo_builder_state.h"

namespace gnbench::topo {

void Builder::PlaceStations() {
  const double off = o_.station_offset;
  for (size_t b = 0; b < branches_.size(); ++b) {
    const Branch& br = branches_[b];
    if (!br.alive) continue;
    const bool aa = Active(br.a), ab = Active(br.b);
    const double len = br.length();
    std::vector<double> ts;
    if (aa && ab) {
      if (len >= 2 * off + o_.station_gap) {
        // Long stretches get stations in between, no farther apart than station_spacing.
        const double inner = len - 2 * off;
        const int gaps = std::max(1, static_cast<int>(std::ceil(inner / o_.station_spacing)));
        for (int k = 0; k <= gaps; ++k) ts.push_back(off + inner * k / gaps);
      } else {
        ts = {len / 2};
      }
    } else if (aa) {
      ts = {std::min(off, len / 2)};
    } else if (ab) {
      ts = {len - std::min(off, len / 2)};
    }
    for (double t : ts) {
      Station s;
      s.branch = static_cast<int>(b);
      s.t = t;
      const double h = std::min(0.3, len / 4);
      s.heading = HeadingOf(At(br, t + h) - At(br, t - h));
      s.pos = Passable(At(br, t));
      s.region = RegionAt(s.pos);
      stations_.push_back(s);
    }
  }
}

int Builder::NearStation(int b, bool at_a) const {
  int best = -1;
  for (size_t i = 0; i < stations_.size(); ++i) {
    if (stations_[i].branch != b) continue;
    if (best < 0 ||
        (at_a ? stations_[i].t < stations_[best].t : stations_[i].t > stations_[best].t)) {
      best = static_cast<int>(i);
    }
  }
  return best;
}

std::optional<Behavior> Builder::BehaviorOf(double turn, bool into_room) const {
  const double a = std::abs(turn);
  if (a > Radians(o_.u_turn_angle)) return std::nullopt;
  if (a <= Radians(o_.straight_angle))
    return into_room ? Behavior::kStraight : Behavior::kCorridorFollow;
  return turn > 0 ? Behavior::kTurnLeft : Behavior::kTurnRight;
}

// Rooms with at least one attached door: a room node and a door node per door. The room node of
// each room index, -1 for none.
std::vector<int> Builder::EmitRooms(std::vector<OutNode>& nodes, std::vector<OutEdge>& edges) {
  std::vector<int> room_node(area_.rooms.size(), -1);
  std::map<int, std::vector<int>> doors_of_room;
  for (size_t k = 0; k < doors_.size(); ++k) {
    if (doors_[k].vertex >= 0) doors_of_room[doors_[k].room].push_back(static_cast<int>(k));
  }
  for (size_t r = 0; r < area_.rooms.size(); ++r) {
    const Room& room = area_.rooms[r];
    auto it = doors_of_room.find(static_cast<int>(r));
    if (it == doors_of_room.end()) {
      if (kind_[r] == Kind::kRoom) stats_.rooms_without_door.push_back(room.name);
      continue;
    }
    std::vector<int>& list = it->second;
    // The widest opening is the room's main door; the room node lies behind it.
    const int main = *std::max_element(list.begin(), list.end(), [&](int x, int y) {
      return doors_[x].cells.size() < doors_[y].cells.size();
    });
    const Door& m = doors_[main];
    const Vec dir = PixelDirection(m.inward);
    const double d = o_.room_depth;
    const Vec pos = InsideRoom(m.doorway, dir, m.room, {d, 0.75 * d, 1.25 * d, 0.6 * d, 1.5 * d},
                               m.node + dir * (0.2 / res_));
    room_node[r] = static_cast<int>(nodes.size());
    nodes.push_back({room.name, pos, "room"});
    ++stats_.rooms_with_node;
    for (size_t i = 0; i < list.size(); ++i) {
      Door& door = doors_[list[i]];
      door.name = room.name + (list.size() == 1 ? "_door" : "_door" + std::to_string(i + 1));
      door.node_index = static_cast<int>(nodes.size());
      nodes.push_back({door.name, door.node, "door"});
      stats_.door_widths_m.push_back(door.width);
      edges.push_back({room_node[r], door.node_index, Behavior::kFindDoor});
      ++stats_.doors;
    }
  }
  return room_node;
}

// Stations, numbered per corridor room in image order: a node for each direction.
void Builder::EmitStations(std::vector<OutNode>& nodes) {
  std::vector<int> order(stations_.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int x, int y) {
    const Station &a = stations_[x], &b = stations_[y];
    return std::make_tuple(a.region, a.pos.x(), a.pos.y(), x) <
           std::make_tuple(b.region, b.pos.x(), b.pos.y(), y);
  });
  std::map<std::string, int> count;
  for (int i : order) {
    Station& s = stations_[i];
    const std::string base = s.region + "-" + std::to_string(++count[s.region]);
    for (int forward = 1; forward >= 0; --forward) {
      const double h = forward ? s.heading : WrapAngle(s.heading + kPi);
      // Each of the pair sits a little to the right of its direction, as the authors draw them.
      const Vec pos = s.pos + PixelDirection(h - kPi / 2) * (0.05 / res_);
      (forward ? s.forward : s.backward) = static_cast<int>(nodes.size());
      // The twins' letters are opposite even where the heading lies between two axes.
      const char letter = DirectionLetter(s.heading);
      nodes.push_back({base + (forward ? letter : OppositeDirection(letter)), pos, "corridor"});
    }
  }
  stats_.stations = static_cast<int>(stations_.size());
}

// Along each branch: cf between its stations.
void Builder::EmitCorridorEdges(std::vector<OutEdge>& edges) const {
  for (size_t b = 0; b < branches_.size(); ++b) {
    if (!branches_[b].alive) continue;
    std::vector<int> on;
    for (size_t i = 0; i < stations_.size(); ++i) {
      if (stations_[i].branch == static_cast<int>(b)) on.push_back(static_cast<int>(i));
    }
    std::sort(on.begin(), on.end(), [&](int x, int y) { return stations_[x].t < stations_[y].t; });
    for (size_t i = 0; i + 1 < on.size(); ++i) {
      edges.push_back(
          {stations_[on[i]].forward, stations_[on[i + 1]].forward, Behavior::kCorridorFollow});
      edges.push_back(
          {stations_[on[i + 1]].backward, stations_[on[i]].backward, Behavior::kCorridorFollow});
    }
  }
}

// The ends of the branches at vertex v that have a station: where the robot arrives and departs.
std::vector<Builder::End> Builder::EndsAt(int v) const {
  const Vertex& vx = vertices_[v];
  std::vector<End> ends;
  std::set<int> seen_branch;
  for (int b : vx.branches) {
    const Branch& br = branches_[b];
    // A self-loop has both its ends here.
    std::vector<bool> sides;
    if (br.a == v) sides.push_back(true);
    if (br.b == v) sides.push_back(false);
    if (!seen_branch.insert(b).second) continue;
    for (bool at_a : sides) {
      const int s = NearStation(b, at_a);
      if (s < 0) continue;
      ends.push_back({s, at_a ? stations_[s].backward : stations_[s].forward,
                      at_a ? stations_[s].forward : stations_[s].backward,
                      WrapAngle(EndHeading(br, at_a) + kPi)});
    }
  }
  return ends;
}

// At a transition: turns between its corridors, and into and out of its doors' rooms.
void Builder::EmitTransition(int v, const std::vector<int>& room_node,
                             std::vector<OutEdge>& edges) {
  const Vertex& vx = vertices_[v];
  switch (vx.kind) {
    case VertexKind::kCorner:
      ++stats_.corners;
      break;
    case VertexKind::kDoor:
      break;
    default:
      if (Degree(v) >= 3) ++stats_.junctions;
      if (Degree(v) == 1) ++stats_.dead_ends;
  }
  const std::vector<End> ends = EndsAt(v);
  for (const End& e1 : ends) {
    for (const End& e2 : ends) {
      if (&e1 == &e2 || e1.station == e2.station) continue;
      if (auto bh = BehaviorOf(WrapAngle(e2.in + kPi - e1.in), false)) {
        edges.push_back({e1.arrive, e2.depart, *bh});
      }
    }
  }
  for (int k : vx.doors) {
    const Door& door = doors_[k];
    if (door.node_index < 0) continue;
    const int room = room_node[door.room];
    const double out = WrapAngle(door.inward + kPi);
    for (const End& e : ends) {
      if (auto bh = BehaviorOf(WrapAngle(door.inward - e.in), true)) {
        edges.push_back({e.arrive, room, *bh});
      }
      // Not to a station that lies behind the corridor's direction from the door node: a
      // door joined to a junction beyond that station would send the robot back past it.
      const double back = WrapAngle(HeadingOf(stations_[e.station].pos - door.node) - e.in);
      if (std::abs(back) < kPi - Radians(o_.exit_back_angle)) continue;
      if (auto bh = BehaviorOf(WrapAngle(e.in + kPi - out), false)) {
        edges.push_back({door.node_index, e.depart, *bh});
      }
    }
    // No edge from a door node into the room of another door here (the authors' s straight
    // across a corridor): the robot crossing passes the corridor's stations, which the
    // annotator takes for nodes off the plan; on procedural floors the expert's success fell
    // from 95.5 % to 93-94 % with them (docs/topo.md).
  }
}

// The authors' json: an oval and a name per node, a line and a behaviour per edge.
nlohmann::json GraphJson(const std::vector<OutNode>& nodes, const std::vector<OutEdge>& edges) {
  nlohmann::json ovals = nlohmann::json::array(), texts = nlohmann::json::array(),
                 lines = nlohmann::json::array();
  auto round = [](double x) { return std::round(x * 1000.0) / 1000.0; };
  for (size_t i = 0; i < nodes.size(); ++i) {
    const double x = round(nodes[i].pos.y()), y = round(nodes[i].pos.x());
    const std::string tag = "node_" + std::to_string(i);
    const char* colour = nodes[i].kind == "corridor" ? "blue" : "red";
    ovals.push_back(
        {x - 3, y - 3, x + 3, y + 3, {{"tags", tag}, {"outline", colour}, {"fill", colour}}});
    texts.push_back({x, y + 8, {{"text", nodes[i].name}, {"tags", tag}, {"fill", "blue"}}});
  }
  for (size_t j = 0; j < edges.size(); ++j) {
    const OutEdge& e = edges[j];
    const Vec& a = nodes[e.source].pos;
    const Vec& b = nodes[e.target].pos;
    const std::string tags = "edge_" + std::to_string(j) + " node_" + std::to_string(e.source) +
                             " node_" + std::to_string(e.target);
    lines.push_back({round(a.y()),
                     round(a.x()),
                     round(b.y()),
                     round(b.x()),
                     {{"tags", tags}, {"arrow", "last"}, {"fill", "green"}}});
    texts.push_back({round((a.y() + b.y()) / 2),
                     round((a.x() + b.x()) / 2),
                     {{"text", BehaviorName(e.behavior)}, {"tags", tags}, {"fill", "blue"}}});
  }
  return {{"oval", ovals}, {"text", texts}, {"line", lines}};
}

}  // namespace gnbench::topo

namespace gnbench {

nlohmann::json GraphJsonOf(const TopoMap& topo) {
  std::vector<topo::OutNode> nodes;
  std::vector<topo::OutEdge> edges;
  for (const Node& n : topo.nodes) {
    nodes.push_back({n.name, {n.pixel.y(), n.pixel.x()}, NodeKindName(n.kind)});
  }
  for (const Edge& e : topo.edges) edges.push_back({e.source, e.target, e.behavior});
  return topo::GraphJson(nodes, edges);
}

}  // namespace gnbench

namespace gnbench::topo {

TopoBuildResult Builder::Emit() {
  std::vector<OutNode> nodes;
  std::vector<OutEdge> edges;
  const std::vector<int> room_node = EmitRooms(nodes, edges);
  EmitStations(nodes);
  EmitCorridorEdges(edges);
  for (size_t v = 0; v < vertices_.size(); ++v) {
    const Vertex& vx = vertices_[v];
    if (!vx.alive || vx.branches.empty()) continue;
    EmitTransition(static_cast<int>(v), room_node, edges);
  }
  // One edge per ordered pair (the first made), in a stable order.
  std::sort(edges.begin(), edges.end(), [&](const OutEdge& a, const OutEdge& b) {
    return std::tie(nodes[a.source].name, nodes[a.target].name) <
           std::tie(nodes[b.source].name, nodes[b.target].name);
  });
  edges.erase(std::unique(edges.begin(), edges.end(),
                          [](const OutEdge& a, const OutEdge& b) {
                            return a.source == b.source && a.target == b.target;
                          }),
              edges.end());
  TopoBuildResult result;
  result.graph = GraphJson(nodes, edges);
  result.stats = stats_;
  return result;
}

}  // namespace gnbench::topo
