#include "server/nav/subgraph.h"

#include <algorithm>
#include <deque>
#include <stdexcept>

namespace gnbench {
namespace {

// Hops from `centre` along out-edges (forward) or in-edges (backward), up to `limit`.
std::vector<int> Within(const TopoMap& topo, int centre, int limit, bool forward) {
  std::vector<int> hops(topo.nodes.size(), -1);
  std::deque<int> queue = {centre};
  hops[centre] = 0;
  while (!queue.empty()) {
    const int n = queue.front();
    queue.pop_front();
    if (hops[n] == limit) continue;
    for (int e : forward ? topo.out_edges[n] : topo.in_edges[n]) {
      const int m = forward ? topo.edges[e].target : topo.edges[e].source;
      if (hops[m] < 0) {
        hops[m] = hops[n] + 1;
        queue.push_back(m);
      }
    }
  }
  return hops;
}

}  // namespace

bool Subgraph::HasEdge(int e) const { return std::binary_search(edges.begin(), edges.end(), e); }
bool Subgraph::HasNode(int n) const { return std::binary_search(nodes.begin(), nodes.end(), n); }

Subgraph CropSubgraph(const TopoMap& topo, int centre, int ahead, int behind) {
  if (centre < 0 || centre >= static_cast<int>(topo.nodes.size()))
    throw std::out_of_range("crop centre out of range");
  const std::vector<int> fwd = Within(topo, centre, ahead, true);
  const std::vector<int> bwd = Within(topo, centre, behind, false);
  Subgraph s;
  s.centre = centre;
  for (size_t n = 0; n < topo.nodes.size(); ++n) {
    if (fwd[n] >= 0 || bwd[n] >= 0) s.nodes.push_back(static_cast<int>(n));
  }
  for (size_t e = 0; e < topo.edges.size(); ++e) {
    if (s.HasNode(topo.edges[e].source) && s.HasNode(topo.edges[e].target))
      s.edges.push_back(static_cast<int>(e));
  }
  return s;
}

}  // namespace gnbench
