#pragma once
// The topological map builder's state and stages (internal to server/area): one Builder over one
// build state, its stages defined by file: topo_label.cc (rooms and doors), topo_skeleton.cc (the
// corridors' centre lines and their graph), topo_regions.cc (joining and simplifying it),
// topo_geometry.cc (doors attached, corners), topo_emit.cc (stations and the authors' json).
// topo_builder.cc runs them in order (Builder::Run).
#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

#include "server/area/tasks.h"
#include "server/area/topo_builder.h"
#include "server/common/angles.h"

namespace gnbench::topo {

// (row, col) offsets: 4-neighbourhood, then the 8-neighbourhood in Zhang-Suen's order from north.
constexpr int kN4[4][2] = {{-1, 0}, {0, 1}, {1, 0}, {0, -1}};
constexpr int kN8[8][2] = {{-1, 0}, {-1, 1}, {0, 1}, {1, 1}, {1, 0}, {1, -1}, {0, -1}, {-1, -1}};

using Vec = Eigen::Vector2d;  // (row, col) in pixels, unless named world

enum class Kind { kNone, kRoom, kCorridor };

// Heading in the world frame of a pixel displacement (rows grow downwards, y upwards).
inline double HeadingOf(const Vec& d) { return std::atan2(-d.x(), d.y()); }
// A unit pixel displacement of a world heading.
inline Vec PixelDirection(double heading) { return {-std::sin(heading), std::cos(heading)}; }

// 'r', 'l', 'u' or 'd': the image axis closest to a world heading.
inline char DirectionLetter(double heading) {
  const double c = std::cos(heading), s = std::sin(heading);
  if (std::abs(c) >= std::abs(s)) return c >= 0 ? 'r' : 'l';
  return s >= 0 ? 'u' : 'd';
}

struct Door {
  int room = 0;                // index into area.rooms
  Pixel doorway;               // the clearest cell of the opening, room side
  std::vector<Pixel> cells;    // room-side cells of the opening
  std::vector<Pixel> outside;  // corridor-side cells of the opening
  double inward = 0.0;         // world heading from the corridor into the room
  Vec node;                    // door node, pixels
  double width = 0.0;          // m
  int vertex = -1;             // transition it attaches to
  std::string name;
  int node_index = -1;
};

struct Branch {
  int a = -1, b = -1;       // vertices at path.front() and path.back()
  std::vector<Pixel> path;  // skeleton pixels, a to b
  std::vector<double> arc;  // metres from path.front()
  bool alive = true;
  double length() const { return arc.empty() ? 0.0 : arc.back(); }
};

enum class VertexKind { kJunction, kCorner, kDoor, kEnd };

struct Vertex {
  Vec pos;                    // pixels
  std::vector<int> branches;  // a self-loop appears twice
  std::vector<int> doors;
  VertexKind kind = VertexKind::kJunction;
  bool alive = true;
  double reach = 0.0;  // m along its corridors that belong to it (half an opening's width)
  bool tip = false;    // an end of the thinned skeleton itself (not one left by cutting)
};

struct Station {
  int branch = -1;
  double t = 0.0;                   // arc position
  Vec pos;                          // pixels
  double heading = 0;               // world heading of travel from branch.a to branch.b
  std::string region;               // corridor room it lies in
  int forward = -1, backward = -1;  // node indices: towards b, towards a
};

// A node and an edge of the map written (Builder::Emit).
struct OutNode {
  std::string name;
  Vec pos;           // pixels
  std::string kind;  // "room", "door" or "corridor"
};

struct OutEdge {
  int source, target;
  Behavior behavior;
};

nlohmann::json GraphJson(const std::vector<OutNode>& nodes, const std::vector<OutEdge>& edges);

// The stages run in Run's order; each reads what the ones before it left in the build state.
// Public for the stages' unit tests (tests/area/topo_*_test.cc), which run a prefix of them on a
// small grid and read the state through the accessors.
class Builder {
 public:
  Builder(const Area& area, const TopoBuildOptions& o)
      : area_(area), o_(o), res_(area.resolution()), rows_(area.rows), cols_(area.cols) {}

  TopoBuildResult Run();

  // The build state.
  const Grid<uint8_t>& passable() const { return passable_; }
  const Grid<int>& label() const { return label_; }
  const Grid<uint8_t>& corridor() const { return corridor_; }
  const Grid<uint8_t>& skeleton() const { return skeleton_; }
  const Grid<int>& region() const { return region_; }
  const std::vector<Door>& doors() const { return doors_; }
  const std::vector<Vertex>& vertices() const { return vertices_; }
  const std::vector<Branch>& branches() const { return branches_; }
  const std::vector<Station>& stations() const { return stations_; }
  const std::set<int>& branchless() const { return branchless_; }

 private:
  const Area& area_;
  const TopoBuildOptions& o_;
  const double res_;
  const int rows_, cols_;
  std::vector<Kind> kind_;  // per room index
  Grid<uint8_t> passable_;
  Grid<int> label_;         // room index per passable cell, -1 none
  Grid<uint8_t> corridor_;  // passable corridor cells, holes filled
  Grid<uint8_t> skeleton_;
  Grid<int> region_;  // corridor room index of each corridor_ cell
  std::vector<Door> doors_;
  std::vector<Vertex> vertices_;
  std::vector<Branch> branches_;
  std::vector<Station> stations_;
  TopoBuildStats stats_;
  std::set<int> branchless_;  // corridor rooms whose skeleton has no branch (ConnectRegions)
  Grid<uint8_t> scratch_;

 public:
  bool In(int r, int c) const { return r >= 0 && c >= 0 && r < rows_ && c < cols_; }
  Kind KindAt(int r, int c) const;
  double Clearance(const Vec& p) const;

  // ------------------------------------------------------------------ rooms and free space
  void Label();

  // Cells reached from `seeds` through passable cells of room `room` (or any corridor when
  // room < 0) within `depth` cells; their mean.
  Vec GrowMean(const std::vector<Pixel>& seeds, int room, int depth) const;

  // The first of `depths` (metres along `dir` from `from`) that lands on a passable cell of
  // `room`; `fallback` when none does.
  Vec InsideRoom(const Pixel& from, const Vec& dir, int room, std::initializer_list<double> depths,
                 const Vec& fallback) const;

  void FindDoors();

  // ------------------------------------------------------------------ corridor skeleton
  void Skeleton();
  std::unordered_map<int, int> RoomIndexOfId() const;  // room id -> index into area.rooms
  // The corridor rooms' cells, shaped by their walls, not their furniture.
  void MarkCorridors(const std::unordered_map<int, int>& index_of_id);
  void FillHoles();  // small enclosed holes (furniture, pillars) become corridor
  // Each corridor cell's corridor room; the skeleton starts as the corridors less their borders.
  void AssignRegions(const std::unordered_map<int, int>& index_of_id);
  void Thin();  // Zhang-Suen thinning of each corridor room on its own

  // Open spaces (lounge, openspace) are hubs: their medial axis wanders among their furniture and
  // corners, so they are crossed in straight lines between their openings instead. So is a
  // corridor room that thins to no branch at all (a lobby about as wide as it is long thins to a
  // point): without it the corridors that open onto it would not meet.
  bool IsHub(int region) const;

  int SkeletonDegree(int r, int c) const;

  void FinishBranch(Branch& b);

  int AddBranch(int a, int b, std::vector<Pixel> path);

  void BuildGraph();
  Grid<int> ClusterVertices();
  void TraceBranch(int v, const Pixel& from, const Pixel& first, const Grid<int>& vertex_of,
                   Grid<uint8_t>& visited);

  int Degree(int v) const { return static_cast<int>(vertices_[v].branches.size()); }

  int NewVertex(const Vec& pos);

  // The pixels of the straight segment from a to b, both ends included.
  static std::vector<Pixel> Line(const Vec& a, const Vec& b);

  // The vertex at path index i of branch b: its end vertex, or a new one splitting it.
  int VertexAt(int b, size_t i);

  // Where two corridor rooms meet (an opening between their cells), a branch joins the nearest
  // points of their centre lines through the opening's middle.
  void ConnectRegions();
  void FindBranchless();
  struct Opening {  // cells where corridor rooms a < b meet
    std::vector<Pixel> cells;
    int a, b;
  };
  std::vector<Opening> FindOpenings() const;
  // The skeleton vertex of `region` nearest `mid` through its cells (splitting a branch), or -1.
  int NearestSkeletonVertex(int region, const Pixel& mid);
  void JoinOpening(const Opening& o, std::map<int, std::vector<int>>& hub_portals);
  void CrossHub(int region, std::vector<int>& portals);

  void Detach(int b);

  // Joins the two branches meeting at a vertex of degree 2 into one.
  bool Dissolve(int v);

  void Simplify();

  // ------------------------------------------------------------------ transitions
  // Splits branch b at path index i; returns the new vertex.
  int Split(int b, size_t i, VertexKind kind);

  struct Hit {
    int door;
    double t;
  };

  // The skeleton pixel nearest each opening through the corridor's space: hits by branch.
  std::map<int, std::vector<Hit>> FindHits();

  // What leads to no door is no corridor of the map: dead ends without a door are cut back, and of
  // two branches between the same junctions (around a wall island) without doors the longer goes.
  void PruneDoorless();

  void AttachDoors();

  void Join(int door, int vertex);

  // Position along a branch at arc t (pixels), by the nearest path index.
  Vec At(const Branch& br, double t) const;

  // Whether the straight segment between two pixels runs through the corridor mask only.
  bool Visible(const Vec& a, const Vec& b) const;

  // Douglas-Peucker on path indices [i, j]: the kept indices strictly between them.
  void Simplify(const std::vector<Pixel>& path, size_t i, size_t j, double tolerance,
                std::vector<size_t>& kept) const;

  // The centre line of a branch as a polygon: within the tolerance of its half-width, or
  // straight where one can see along it. Indices into its path, ends included.
  std::vector<size_t> Polygon(const Branch& br) const;

  // The world heading leaving a branch's end (a when at_a) along it: towards the first vertex of
  // its polygon at least heading_reach away (or its other end), so that the centre line's bends
  // towards a door recess or around furniture do not count.
  double EndHeading(const Branch& br, bool at_a) const;

  void SplitCorners();

  // ------------------------------------------------------------------ stations and edges
  std::string RegionAt(const Vec& p) const;

  // A passable corridor cell near p (p itself when it is one).
  Vec Passable(const Vec& p) const;

  bool Active(int v) const { return Degree(v) >= 2 || !vertices_[v].doors.empty(); }

  void PlaceStations();

  // The station of branch b nearest its end at vertex v (side a when at_a).
  int NearStation(int b, bool at_a) const;

  // The behaviour of a turn (radians, left positive) at a transition, none past a U-turn.
  std::optional<Behavior> BehaviorOf(double turn, bool into_room) const;
  std::vector<int> EmitRooms(std::vector<OutNode>& nodes, std::vector<OutEdge>& edges);
  void EmitStations(std::vector<OutNode>& nodes);
  void EmitCorridorEdges(std::vector<OutEdge>& edges) const;
  struct End {
    int station, arrive, depart;
    double in;  // world heading arriving at the vertex
  };
  std::vector<End> EndsAt(int v) const;
  void EmitTransition(int v, const std::vector<int>& room_node, std::vector<OutEdge>& edges);

  TopoBuildResult Emit();
};

}  // namespace gnbench::topo
