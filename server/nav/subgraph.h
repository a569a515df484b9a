#pragma once
// The GLN's subgraph crop (the paper's Sec. V-C): the nodes at most 3 edges ahead of the centre
// (following edges forwards) and at most 2 edges behind it (following edges backwards), and the
// edges between kept nodes.
#include <vector>

#include "server/area/topo_map.h"

namespace gnbench {

struct Subgraph {
  int centre = -1;
  std::vector<int> nodes;  // sorted node indices of the topological map
  std::vector<int> edges;  // sorted edge indices whose ends are both kept
  bool HasEdge(int e) const;
  bool HasNode(int n) const;
};

Subgraph CropSubgraph(const TopoMap& topo, int centre, int ahead = 3, int behind = 2);

}  // namespace gnbench
