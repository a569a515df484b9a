#pragma once
// Builds an area's topological map from its metric and semantic layers alone (the png and the
// .mat), by the paper's rules (Sec. III): a node per room, a node per room door, find door from
// each room node to its door nodes, corridors as pairs of directed nodes placed on either side of
// every transition (a junction, a corner, a door), entering a room into the room node, exiting a
// room from the door node, and each edge labelled cf, fd, tl, tr or s from the turn it makes.
// docs/topo.md describes the steps and their parameters.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "server/area/area.h"

namespace gnbench {

struct TopoBuildOptions {
  // Cells the robot's centre may occupy: free png cells at least this far from any non-free one.
  double clearance = 0.2;  // m
  // Free cells of no room (door frames, the gaps between rooms' outlines) join the nearest room
  // within this distance; farther ones (outside the building) belong to none.
  double label_reach = 0.6;  // m
  // Obstacles (furniture, pillars) inside a corridor whose footprint, grown by `clearance`, covers
  // less than this are filled before the corridor skeleton is traced, so that a corridor has one
  // centre line rather than a loop around each of them.
  double max_hole_area = 4.0;  // m^2
  // A skeleton branch that ends in the open and is shorter than spur_length plus the corridor's
  // half-width at its junction is a spur of the thinning, not a corridor.
  double spur_length = 1.0;  // m
  // Junctions closer than this (or than the corridor's half-width there) are one junction.
  double junction_merge = 0.8;  // m
  // Doors whose corridor points lie closer than this along the corridor share one transition,
  // and a door this close to a junction or corner joins it.
  double door_merge = 0.7;  // m
  // A junction reaches this many times its clearance (the corridor's half-width there) along
  // each corridor: a door within that reach opens onto the junction itself.
  double junction_reach = 1.25;
  // Corners: the corridor's centre line is simplified to a polygon (Douglas-Peucker) within
  // max(corner_tolerance, corner_tolerance_share * its median half-width); a vertex of it turning
  // by more than corner_angle (the turns within corner_window of each other summed) is a corner.
  double corner_tolerance = 0.3;        // m
  double corner_tolerance_share = 1.0;  // of the half-width
  double corner_angle = 55.0;           // degrees
  double corner_window = 1.2;           // m
  // A station (a pair of directed corridor nodes) lies this far from the transition it precedes
  // or follows; transitions closer than twice this plus station_gap share one station halfway.
  double station_offset = 0.9;   // m
  double station_gap = 1.0;      // m
  double station_spacing = 6.0;  // m: the most between two stations of one stretch
  // A corridor's direction at a transition: towards its centre line this far from it.
  double heading_reach = 2.0;  // m
  // The door node lies this far inside the room from the doorway, the room node this far.
  double door_depth = 0.3;  // m
  double room_depth = 0.8;  // m
  // A turn of at most straight_angle is cf (between corridors, or leaving a room) or s (into a
  // room); past u_turn_angle there is no edge.
  double straight_angle = 45.0;  // degrees
  double u_turn_angle = 150.0;   // degrees
  // No edge from a door node to a departing station that lies more than this off that
  // corridor's direction, seen from the door node (behind the robot once it has turned).
  double exit_back_angle = 120.0;  // degrees
};

// What the builder saw, for its report (gnbench-maps topo prints it).
struct TopoBuildStats {
  int rooms_with_node = 0;
  std::vector<std::string> rooms_without_door;  // rooms with no door to a corridor
  int doors = 0;
  std::vector<double> door_widths_m;  // of the doors with a node, in node order
  int junctions = 0;
  int corners = 0;
  int dead_ends = 0;
  int stations = 0;
};

struct TopoBuildResult {
  // The authors' Tk canvas format (maps README "Topological map json"): oval, text and line.
  nlohmann::json graph;
  TopoBuildStats stats;
};

// Deterministic: the same layers and options give the same json, byte for byte once dumped.
TopoBuildResult BuildTopoMap(const Area& area, const TopoBuildOptions& options = {});

// A topological map in the authors' json, as BuildTopoMap writes its own (nodes and edges in
// index order, node sizes not written): SetGraph of it gives the same nodes and edges back.
nlohmann::json GraphJsonOf(const TopoMap& topo);

// The options by their field names above (clearance, station_gap, ...), in declaration order.
std::vector<std::string> TopoOptionNames();
// Sets one option from its field name and a number (gnbench-maps topo --param NAME=VALUE). Throws
// std::invalid_argument, starting "NAME=VALUE: ", with the reason: an unknown name, a value that
// is not a number, a negative length or an angle outside 0-180 degrees; nothing is set then.
void SetTopoOption(TopoBuildOptions& options, const std::string& name, const std::string& value);

}  // namespace gnbench
