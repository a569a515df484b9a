// Writes gnbench's own demo area: a small office floor in the upstream GraphNav bundle format
// (yaml, png, mat, graph json, tasks json), so that one importer reads everything. Over 400
// lines for a reason: the floor's whole layout (walls, rooms, doors, furniture, the graph's nodes
// and edges) is data written out here, in one place, where tests/area/demo_area_test.cc checks it.
//
//   gnbench-make-demo-area --out maps/demo
//
// Layout (metres, world frame, origin at the bottom-left pixel): a 22 m east-west corridor
// (hallway_1) with a T-junction into a 7 m north-south corridor (hallway_2); eight rooms with
// one door each (four south of hallway_1, two north of it, two off hallway_2), furniture in the
// rooms, a bin in the corridor and an overhead sign that only the .mat clutter layer shows.
// The topological map follows the paper's six rules; see the comments at each step.
#include <matio.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "server/area/bundle.h"
#include "server/area/image_io.h"
#include "server/area/mat_writer.h"
#include "server/area/planner.h"
#include "server/common/angles.h"

namespace {
using namespace gnbench;
namespace fs = std::filesystem;

constexpr double kRes = 0.05;
constexpr int kCols = 480;      // 24 m
constexpr int kRows = 320;      // 16 m
constexpr double kWall = 0.05;  // half wall thickness

struct Rect {
  double x0, y0, x1, y1;
};

struct Layers {
  Grid<uint8_t> png{kRows, kCols, 205};        // unknown outside the building
  Grid<uint8_t> occupancy{kRows, kCols, 254};  // .mat: 0 = wall
  Grid<uint8_t> clutter{kRows, kCols, 0};      // .mat: 1 = obstacle seen from above
  Grid<double> semantic{kRows, kCols, 0.0};
};

double CellX(int col) { return col * kRes; }
double CellY(int row) { return (kRows - 1 - row) * kRes; }

template <typename Fn>
void ForCells(const Rect& r, Fn fn) {
  for (int row = 0; row < kRows; ++row) {
    for (int col = 0; col < kCols; ++col) {
      const double x = CellX(col), y = CellY(row);
      if (x >= r.x0 - 1e-9 && x <= r.x1 + 1e-9 && y >= r.y0 - 1e-9 && y <= r.y1 + 1e-9)
        fn(row, col);
    }
  }
}

struct RoomSpec {
  std::string name;
  Rect rect;
  // Door: a 1 m gap centred at (dx, dy) in the wall the room shares with a corridor; `facing`
  // points from the room into the corridor.
  double dx, dy;
  Eigen::Vector2d facing;
  Eigen::Vector2d room_node;
};

// A corridor: nodes in two directed chains along its axis, at positions (arc length from `from`).
struct Corridor {
  std::string name;
  Eigen::Vector2d from, axis;   // axis: unit vector of the positive chain
  char pos_suffix, neg_suffix;  // 'r'/'l' (east/west) or 'u'/'d' (north/south)
  double offset;                // lateral offset of each chain from the centre line
  std::vector<double> stations;
  std::map<double, std::pair<int, int>> nodes;  // station -> (positive node, negative node)
};

struct Graph {
  struct N {
    std::string name;
    Eigen::Vector2d world;
  };
  struct E {
    int s, t;
    std::string label;
  };
  std::vector<N> nodes;
  std::vector<E> edges;
  int Add(const std::string& name, Eigen::Vector2d w) {
    nodes.push_back({name, w});
    return static_cast<int>(nodes.size()) - 1;
  }
  void Link(int s, int t, const std::string& label) { edges.push_back({s, t, label}); }
};

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}
std::string TurnLabel(const Eigen::Vector2d& heading, const Eigen::Vector2d& to) {
  return Cross(heading, to) > 0 ? "tl" : "tr";
}

int FirstAfter(const Corridor& c, double s, bool positive) {
  for (const auto& [st, ids] : c.nodes) {
    if (st > s) return positive ? ids.first : ids.second;
  }
  return -1;
}
int LastBefore(const Corridor& c, double s, bool positive) {
  int out = -1;
  for (const auto& [st, ids] : c.nodes) {
    if (st < s) out = positive ? ids.first : ids.second;
  }
  return out;
}

// Edges between a corridor and a place that opens onto it at station `s`: `exit_node` faces the
// corridor along `facing` (rule 6: exits start at door nodes) and `enter_node` is where entering
// edges end (rule 5: at the room node). Opposite doors also get `s` edges, added by the caller.
void Connect(Graph& g, const Corridor& c, double s, const Eigen::Vector2d& facing, int exit_node,
             int enter_node) {
  const Eigen::Vector2d a = c.axis;
  if (exit_node >= 0) {
    if (int t = FirstAfter(c, s, true); t >= 0) g.Link(exit_node, t, TurnLabel(facing, a));
    if (int t = LastBefore(c, s, false); t >= 0) g.Link(exit_node, t, TurnLabel(facing, -a));
  }
  if (enter_node >= 0) {
    if (int f = LastBefore(c, s, true); f >= 0) g.Link(f, enter_node, TurnLabel(a, -facing));
    if (int f = FirstAfter(c, s, false); f >= 0) g.Link(f, enter_node, TurnLabel(-a, -facing));
  }
}

void BuildCorridorNodes(Graph& g, Corridor& c) {
  std::sort(c.stations.begin(), c.stations.end());
  std::vector<double> merged;  // stations closer than 1 m become one, at their mean
  for (size_t i = 0; i < c.stations.size();) {
    size_t j = i;
    double sum = 0;
    while (j < c.stations.size() && c.stations[j] - c.stations[i] < 1.0) sum += c.stations[j++];
    merged.push_back(sum / (j - i));
    i = j;
  }
  const Eigen::Vector2d left(-c.axis.y(), c.axis.x());
  int k = 1;
  for (double s : merged) {
    const Eigen::Vector2d centre = c.from + c.axis * s;
    const std::string base = c.name + "-" + std::to_string(k++);
    // Rule 4: two sets of nodes, one per direction of the corridor.
    const int p = g.Add(base + c.pos_suffix, centre - left * c.offset);
    const int n = g.Add(base + c.neg_suffix, centre + left * c.offset);
    c.nodes[s] = {p, n};
  }
  for (auto it = c.nodes.begin(); std::next(it) != c.nodes.end(); ++it) {
    g.Link(it->second.first, std::next(it)->second.first, "cf");
    g.Link(std::next(it)->second.second, it->second.second, "cf");
  }
}

// Drops corridor nodes that no plan can pass (no way in or no way out), with their edges.
void PruneDeadEnds(Graph& g, const std::set<int>& corridor_nodes) {
  std::set<int> removed;
  for (bool changed = true; changed;) {
    changed = false;
    for (int n : corridor_nodes) {
      if (removed.count(n)) continue;
      int in = 0, out = 0;
      for (const auto& e : g.edges) {
        if (removed.count(e.s) || removed.count(e.t)) continue;
        in += e.t == n;
        out += e.s == n;
      }
      if (in == 0 || out == 0) {
        removed.insert(n);
        changed = true;
      }
    }
  }
  std::vector<int> remap(g.nodes.size(), -1);
  std::vector<Graph::N> nodes;
  for (size_t i = 0; i < g.nodes.size(); ++i) {
    if (!removed.count(static_cast<int>(i))) {
      remap[i] = static_cast<int>(nodes.size());
      nodes.push_back(g.nodes[i]);
    }
  }
  std::vector<Graph::E> edges;
  for (const auto& e : g.edges) {
    if (remap[e.s] >= 0 && remap[e.t] >= 0) edges.push_back({remap[e.s], remap[e.t], e.label});
  }
  // Names keep their station numbers, with gaps where nodes went (the authors' maps have gaps too).
  g.nodes = std::move(nodes);
  g.edges = std::move(edges);
}

Eigen::Vector2d ToCanvas(const Eigen::Vector2d& w) {  // canvas (x, y) = pixel (col, row)
  return {w.x() / kRes, (kRows - 1) - w.y() / kRes};
}

void WriteMat(const std::string& path, const Layers& L, const std::vector<RoomSpec>& rooms) {
  Grid<int> semantic(kRows, kCols, 0);
  for (size_t i = 0; i < L.semantic.data.size(); ++i) {
    semantic.data[i] = static_cast<int>(L.semantic.data[i]);
  }
  std::vector<MatRoom> list;
  for (size_t i = 0; i < rooms.size(); ++i)
    list.push_back({rooms[i].name, static_cast<int>(i + 1)});
  WriteAreaMat(path, L.occupancy, L.clutter, semantic, list, kRes);
}

// The places: rooms (rule 1: each gets one node) with one door each (rule 2).
std::vector<RoomSpec> DemoRooms() {
  const Eigen::Vector2d N(0, 1), S(0, -1), E(1, 0), W(-1, 0);
  return {
      {"hallway_1", {1, 6, 23, 8}, 0, 0, {0, 0}, {0, 0}},
      {"hallway_2", {11, 8, 13, 15}, 0, 0, {0, 0}, {0, 0}},
      {"office_1", {1, 1, 6, 6}, 3.5, 6, N, {3.5, 3.8}},
      {"office_2", {6, 1, 11, 6}, 8.5, 6, N, {8.5, 3.8}},
      {"conferenceRoom_1", {11, 1, 17, 6}, 14, 6, N, {14, 4.6}},
      {"pantry_1", {17, 1, 23, 6}, 20, 6, N, {20, 3.5}},
      {"office_3", {1, 8, 6, 15}, 3.5, 8, S, {3.5, 11.5}},
      {"office_4", {6, 8, 11, 15}, 11, 12, E, {8.5, 12.0}},
      {"WC_1", {13, 8, 17, 15}, 13, 12, W, {14.8, 12.5}},
      {"office_5", {17, 8, 23, 15}, 20, 8, S, {20, 11.5}},
  };
}

// The png, .mat occupancy, clutter and semantic layers: walls around each room, its door, the
// T-junction and the furniture.
Layers DrawLayers(const std::vector<RoomSpec>& rooms) {
  Layers L;
  ForCells({1, 1, 23, 15}, [&](int r, int c) { L.png.at(r, c) = 254; });
  for (size_t i = 0; i < rooms.size(); ++i) {
    ForCells(rooms[i].rect,
             [&](int r, int c) { L.semantic.at(r, c) = static_cast<double>(i + 1); });
  }
  auto wall = [&](const Rect& r) {
    ForCells(r, [&](int row, int col) {
      L.png.at(row, col) = 0;
      L.occupancy.at(row, col) = 0;
      L.clutter.at(row, col) = 1;
      L.semantic.at(row, col) = 0;
    });
  };
  auto open = [&](const Rect& r, double id) {
    ForCells(r, [&](int row, int col) {
      L.png.at(row, col) = 254;
      L.occupancy.at(row, col) = 254;
      L.clutter.at(row, col) = 0;
      L.semantic.at(row, col) = id;
    });
  };
  for (const RoomSpec& room : rooms) {
    const Rect& q = room.rect;
    wall({q.x0 - kWall, q.y0 - kWall, q.x1 + kWall, q.y0 + kWall});
    wall({q.x0 - kWall, q.y1 - kWall, q.x1 + kWall, q.y1 + kWall});
    wall({q.x0 - kWall, q.y0 - kWall, q.x0 + kWall, q.y1 + kWall});
    wall({q.x1 - kWall, q.y0 - kWall, q.x1 + kWall, q.y1 + kWall});
  }
  open({11 + 2 * kWall, 8 - kWall, 13 - 2 * kWall, 8 - 1e-6}, 1);  // T-junction, hallway_1 side
  open({11 + 2 * kWall, 8, 13 - 2 * kWall, 8 + kWall}, 2);         // and hallway_2 side
  for (size_t i = 2; i < rooms.size(); ++i) {
    const RoomSpec& r = rooms[i];
    const double half = 0.5;
    const Rect gap = r.facing.x() != 0 ? Rect{r.dx - kWall, r.dy - half, r.dx + kWall, r.dy + half}
                                       : Rect{r.dx - half, r.dy - kWall, r.dx + half, r.dy + kWall};
    open(gap, static_cast<double>(i + 1));
  }
  auto furniture = [&](const Rect& r) {
    ForCells(r, [&](int row, int col) {
      L.png.at(row, col) = 0;
      L.clutter.at(row, col) = 1;
    });
  };
  for (const Rect& f : std::vector<Rect>{
           {1.3, 1.2, 2.5, 1.8},
           {5.2, 1.3, 5.8, 2.3},  // office_1: desk, cabinet
           {6.4, 1.2, 7.6, 1.8},
           {9.5, 2.5, 10.0, 3.0},   // office_2: desk, box
           {12.5, 2.2, 15.5, 3.4},  // conferenceRoom_1: table
           {21.8, 1.2, 22.8, 4.5},  // pantry_1: counter
           {1.3, 14.2, 2.5, 14.8},  // office_3: desk
           {6.3, 13.8, 7.5, 14.7},
           {6.2, 9.0, 6.6, 11.0},    // office_4: desk, shelf
           {15.5, 8.8, 15.6, 11.0},  // WC_1: partition
           {21.5, 14.0, 22.7, 14.7},
           {18.0, 13.5, 18.5, 14.0},  // office_5: desk, box
           {16.8, 6.05, 17.2, 6.4},   // hallway_1: bin
       }) {
    furniture(f);
  }
  // An overhead sign across hallway_1: in clutter_grid (seen from above), free at robot height.
  ForCells({9.9, 6.05, 10.1, 7.95}, [&](int r, int c) { L.clutter.at(r, c) = 1; });

  return L;
}

// The topological map by the authors' rules.
Graph BuildDemoGraph(const std::vector<RoomSpec>& rooms) {
  const Eigen::Vector2d E(1, 0), N(0, 1), S(0, -1);
  Graph g;
  std::map<std::string, int> room_node, door_node;
  for (size_t i = 2; i < rooms.size(); ++i) {
    const RoomSpec& r = rooms[i];
    room_node[r.name] = g.Add(r.name, r.room_node);
    const Eigen::Vector2d door = Eigen::Vector2d(r.dx, r.dy) - r.facing * 0.6;
    door_node[r.name] = g.Add(r.name + "_door", door);
    g.Link(room_node[r.name], door_node[r.name], "fd");  // rule 3
  }
  Corridor h1{"hallway_1", {1, 7}, E, 'r', 'l', 0.1, {}, {}};
  Corridor h2{"hallway_2", {12, 8}, N, 'u', 'd', 0.1, {}, {}};
  const double junction = 11.0;  // hallway_2's axis (x = 12) as a station of hallway_1
  for (size_t i = 2; i < rooms.size(); ++i) {
    const RoomSpec& r = rooms[i];
    Corridor& c = r.facing.y() != 0 ? h1 : h2;
    const double s = r.facing.y() != 0 ? r.dx - 1 : r.dy - 8;
    c.stations.push_back(s - 1.2);
    c.stations.push_back(s + 1.2);
  }
  h1.stations.push_back(junction - 1.2);
  h1.stations.push_back(junction + 1.2);
  h2.stations.push_back(1.2);  // just inside hallway_2, after the turn from hallway_1
  BuildCorridorNodes(g, h1);
  BuildCorridorNodes(g, h2);
  // Rooms on a corridor: exits from the door node, entries into the room node (rules 5, 6).
  for (size_t i = 2; i < rooms.size(); ++i) {
    const RoomSpec& r = rooms[i];
    const bool on_h1 = r.facing.y() != 0;
    const double s = on_h1 ? r.dx - 1 : r.dy - 8;
    Connect(g, on_h1 ? h1 : h2, s, r.facing, door_node[r.name], room_node[r.name]);
    for (size_t j = 2; j < rooms.size(); ++j) {  // a door straight across: s into that room
      const RoomSpec& o = rooms[j];
      if (j != i && o.facing == -r.facing &&
          std::abs((on_h1 ? o.dx : o.dy) - (on_h1 ? r.dx : r.dy)) < 0.3) {
        g.Link(door_node[r.name], room_node[o.name], "s");
      }
    }
  }
  // The T-junction: hallway_2 opens onto hallway_1 facing south; its first d node is where its
  // exits start and its first u node where entries end.
  const auto first_h2 = h2.nodes.begin()->second;
  Connect(g, h1, junction, S, first_h2.second, first_h2.first);
  std::set<int> corridor_nodes;
  for (const auto* c : {&h1, &h2}) {
    for (const auto& [s, ids] : c->nodes) {
      corridor_nodes.insert(ids.first);
      corridor_nodes.insert(ids.second);
    }
  }
  PruneDeadEnds(g, corridor_nodes);

  return g;
}

void WriteGraphJson(const Graph& g, const fs::path& path) {
  nlohmann::ordered_json graph;
  graph["oval"] = nlohmann::json::array();
  graph["text"] = nlohmann::json::array();
  graph["line"] = nlohmann::json::array();
  for (size_t i = 0; i < g.nodes.size(); ++i) {
    const Eigen::Vector2d p = ToCanvas(g.nodes[i].world);
    const std::string tag = "node_" + std::to_string(i);
    graph["oval"].push_back({p.x() - 3,
                             p.y() - 3,
                             p.x() + 3,
                             p.y() + 3,
                             {{"tags", tag}, {"outline", "red"}, {"fill", "red"}}});
    graph["text"].push_back(
        {p.x() - 8, p.y() + 8, {{"text", g.nodes[i].name}, {"tags", tag}, {"fill", "blue"}}});
  }
  for (size_t i = 0; i < g.edges.size(); ++i) {
    const auto& e = g.edges[i];
    const Eigen::Vector2d a = ToCanvas(g.nodes[e.s].world), b = ToCanvas(g.nodes[e.t].world);
    const std::string tags = "edge_" + std::to_string(i) + " node_" + std::to_string(e.s) +
                             " node_" + std::to_string(e.t);
    graph["line"].push_back(
        {a.x(), a.y(), b.x(), b.y(), {{"tags", tags}, {"arrow", "last"}, {"fill", "green"}}});
    graph["text"].push_back({(a.x() + b.x()) / 2,
                             (a.y() + b.y()) / 2,
                             {{"text", e.label}, {"tags", tags}, {"fill", "green"}}});
  }
  std::ofstream(path) << graph.dump() << "\n";
}

void WriteDemoYaml(const Graph& g, const std::string& yaml_path, const std::string& stem,
                   const std::string& graph_name) {
  std::ofstream y(yaml_path);
  y << GeneratedBundleYaml(stem, graph_name) << "node_sizes:\n"
    << "    conferenceRoom_1: 1.2\n";
  // Doors with a straight edge across a corridor: larger, so that the robot crossing the
  // corridor stays nearer its door than the corridor nodes beside it (as the authors size
  // their nodes).
  std::set<std::string> straight_doors;
  for (const auto& e : g.edges) {
    if (e.label == "s") straight_doors.insert(g.nodes[e.s].name);
  }
  for (const auto& d : straight_doors) y << "    " << d << ": 1.6\n";
}

// The standard suite: 24 room-to-room tasks in the authors' tasks json format, starting at the
// room node facing the plan's first edge with a fixed offset within 20 degrees.
nlohmann::ordered_json DemoTasks(const Area& area, const std::vector<RoomSpec>& rooms,
                                 const std::string& stem) {
  std::vector<std::string> names;
  for (size_t i = 2; i < rooms.size(); ++i) names.push_back(rooms[i].name);
  nlohmann::ordered_json tasks;
  tasks["area"] = stem;
  tasks["pixel_order"] = "row,col";
  tasks["tasks"] = nlohmann::json::array();
  const double offsets[] = {-15, -8, 0, 6, 12};
  int k = 0;
  for (int step : {1, 3, 5}) {
    for (size_t i = 0; i < names.size(); ++i) {
      const std::string& a = names[i];
      const std::string& b = names[(i + step) % names.size()];
      const int s = area.topo.FindNode(a), t = area.topo.FindNode(b);
      const auto plan = PlanPath(area.topo, s, t);
      if (!plan) throw std::runtime_error("demo: no plan " + a + " -> " + b);
      const double heading =
          area.topo.edges[plan->edges[0]].heading + gnbench::Radians(offsets[k++ % 5]);
      const Pixel sp = area.WorldToPixel(area.topo.nodes[s].world);
      const Pixel ep = area.WorldToPixel(area.topo.nodes[t].world);
      tasks["tasks"].push_back({{"start_room", a},
                                {"end_room", b},
                                {"start_px", {sp.row, sp.col}},
                                {"end_px", {ep.row, ep.col}},
                                {"start_orientation", heading}});
    }
  }
  return tasks;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Writes the gnbench demo area bundle"};
  std::string out = "maps/demo";
  app.add_option("--out", out, "output folder")->required();
  CLI11_PARSE(app, argc, argv);
  fs::create_directories(out);
  const std::vector<RoomSpec> rooms = DemoRooms();
  const Layers L = DrawLayers(rooms);
  const Graph g = BuildDemoGraph(rooms);
  const std::string stem = "demo";
  WritePngGray((fs::path(out) / (stem + ".png")).string(), L.png);
  WriteMat((fs::path(out) / (stem + ".mat")).string(), L, rooms);
  const std::string graph_name = stem + "_graph_v1.json";
  WriteGraphJson(g, fs::path(out) / graph_name);
  const std::string yaml_path = (fs::path(out) / (stem + ".yaml")).string();
  WriteDemoYaml(g, yaml_path, stem, graph_name);
  const Area area = LoadArea(yaml_path);
  const nlohmann::ordered_json tasks = DemoTasks(area, rooms, stem);
  std::ofstream(fs::path(out) / (stem + "_tasks.json")) << tasks.dump(1) << "\n";
  std::printf("wrote %s: %zu nodes, %zu edges, %zu rooms, %zu tasks\n", yaml_path.c_str(),
              area.topo.nodes.size(), area.topo.edges.size(), area.rooms.size(),
              tasks["tasks"].size());
  return 0;
}
