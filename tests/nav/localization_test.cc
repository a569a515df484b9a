// Localisation parts of GraphNav: the subgraph crop, the particle filter, the behaviour selector.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "server/agents/builtin.h"
#include "server/agents/relabel_agent.h"
#include "server/area/bundle.h"
#include "server/eval/executor.h"
#include "server/eval/report.h"
#include "server/expert/expert_agent.h"
#include "server/nav/graphnav_agent.h"
#include "server/nav/gtl_agent.h"
#include "server/nav/particle_filter.h"
#include "server/nav/subgraph.h"
#include "server/nn/sequence_net.h"
#include "tests/support/episodes.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

// Independent of CropSubgraph's BFS: hop counts by repeated relaxation over all edges.
std::vector<int> Hops(const TopoMap& t, int centre, bool forward) {
  std::vector<int> d(t.nodes.size(), 1 << 20);
  d[centre] = 0;
  for (size_t round = 0; round < t.nodes.size(); ++round) {
    bool changed = false;
    for (const auto& e : t.edges) {
      const int from = forward ? e.source : e.target, to = forward ? e.target : e.source;
      if (d[from] + 1 < d[to]) {
        d[to] = d[from] + 1;
        changed = true;
      }
    }
    if (!changed) break;
  }
  return d;
}

void CheckCrops(const Area& area, int every) {
  for (size_t c = 0; c < area.topo.nodes.size(); c += every) {
    const Subgraph s = CropSubgraph(area.topo, static_cast<int>(c));
    const auto fwd = Hops(area.topo, static_cast<int>(c), true),
               bwd = Hops(area.topo, static_cast<int>(c), false);
    std::vector<int> expected;
    for (size_t n = 0; n < area.topo.nodes.size(); ++n) {
      if (fwd[n] <= 3 || bwd[n] <= 2) expected.push_back(static_cast<int>(n));
    }
    EXPECT_EQ(s.nodes, expected) << area.name << " centre " << area.topo.nodes[c].name;
    for (size_t e = 0; e < area.topo.edges.size(); ++e) {
      const bool both =
          s.HasNode(area.topo.edges[e].source) && s.HasNode(area.topo.edges[e].target);
      EXPECT_EQ(s.HasEdge(static_cast<int>(e)), both);
    }
  }
}

TEST(Subgraph, ThreeAheadTwoBehindMatchesAnIndependentSearch) {
  CheckCrops(LoadArea(testing::DemoYaml()), 1);
  if (testing::HaveSharedMaps()) {
    const Area a3 = LoadArea(testing::SharedYaml("area_3"));
    CheckCrops(a3, 7);
    // A crop is a neighbourhood, not the map.
    const Subgraph s = CropSubgraph(a3.topo, 0);
    EXPECT_LT(s.nodes.size(), a3.topo.nodes.size() / 2);
  }
}

TEST(ParticleFilter, APerfectMeasurementConcentratesOnTheTrueNode) {
  const Area area = LoadArea(testing::DemoYaml());
  const TopoMap& t = area.topo;
  const int start = t.FindNode("hallway_1-5r");
  ASSERT_GE(start, 0);
  const int truth = t.edges[t.out_edges[start].front()].target;
  ParticleFilter pf(t, 500, 1);
  pf.Reset(start);
  pf.Predict();
  std::vector<double> edge_p(t.edges.size(), 0.0);
  for (int e : t.out_edges[truth]) edge_p[e] = 1.0 / t.out_edges[truth].size();
  pf.Update(ParticleFilter::NodeLikelihood(t, edge_p));
  EXPECT_EQ(pf.Estimate(), truth);
  EXPECT_DOUBLE_EQ(pf.Histogram()[truth], 1.0);
}

TEST(ParticleFilter, AUniformMeasurementSpreadsAsTheMotionModelSays) {
  const Area area = LoadArea(testing::DemoYaml());
  const TopoMap& t = area.topo;
  const int start = t.FindNode("hallway_1-5r");
  const int n = 200000;
  ParticleFilter pf(t, n, 7);
  pf.Reset(start);
  pf.Predict();
  pf.Update(std::vector<double>(t.nodes.size(), 1.0));
  const std::vector<double> h = pf.Histogram();
  // Closed form after one step: 0.8 at the start, 0.2 / k on each of its k successors.
  const double k = static_cast<double>(t.out_edges[start].size());
  ASSERT_GE(k, 2);
  auto tol = [&](double p) {
    return 5 * std::sqrt(p * (1 - p) / n) * 2;
  };  // resampling doubles the variance at most
  EXPECT_NEAR(h[start], 0.8, tol(0.8));
  std::vector<int> reachable = {start};
  for (int e : t.out_edges[start]) {
    EXPECT_NEAR(h[t.edges[e].target], 0.2 / k, tol(0.2 / k)) << t.nodes[t.edges[e].target].name;
    reachable.push_back(t.edges[e].target);
  }
  for (int p : pf.particles()) {
    EXPECT_NE(std::find(reachable.begin(), reachable.end(), p), reachable.end())
        << "a particle moved two edges";
  }
  // Seeded: the same seed, the same particles.
  ParticleFilter again(t, n, 7);
  again.Reset(start);
  again.Predict();
  again.Update(std::vector<double>(t.nodes.size(), 1.0));
  EXPECT_EQ(again.particles(), pf.particles());
}

// With the neighbour motion model a moving particle goes to either end of an edge its node is on
// (the map's edges read both ways): after one step 0.8 at the start and 0.2 / k on each of its k
// neighbours, predecessors included, each counted once.
TEST(ParticleFilter, TheNeighbourMotionModelMovesAlongEdgesBothWays) {
  const Area area = LoadArea(testing::DemoYaml());
  const TopoMap& t = area.topo;
  const int start = t.FindNode("hallway_1-5r");
  std::vector<int> want;  // an independent list: successors in edge order, then predecessors
  for (int e : t.out_edges[start]) want.push_back(t.edges[e].target);
  for (int e : t.in_edges[start]) {
    const int s = t.edges[e].source;
    if (s != start && std::find(want.begin(), want.end(), s) == want.end()) want.push_back(s);
  }
  ASSERT_GT(want.size(),
            t.out_edges[start].size());  // the start has a predecessor that is no successor
  const int n = 200000;
  ParticleFilter pf(t, n, 7, 0.8, ParticleFilter::Motion::kNeighbours);
  EXPECT_EQ(pf.moves(start), want);
  ParticleFilter successors(t, 1, 7);
  EXPECT_EQ(successors.moves(start).size(), t.out_edges[start].size());
  pf.Reset(start);
  pf.Predict();
  pf.Update(std::vector<double>(t.nodes.size(), 1.0));
  const std::vector<double> h = pf.Histogram();
  const double k = static_cast<double>(want.size());
  auto tol = [&](double p) { return 5 * std::sqrt(p * (1 - p) / n) * 2; };
  EXPECT_NEAR(h[start], 0.8, tol(0.8));
  for (int m : want) EXPECT_NEAR(h[m], 0.2 / k, tol(0.2 / k)) << t.nodes[m].name;
  double listed = h[start];
  for (int m : want) listed += h[m];
  EXPECT_NEAR(listed, 1.0, 1e-9) << "a particle moved off the start's edges";
}

TEST(BehaviorSelector, OffPlanEstimatesKeepTheLastValidBehaviour) {
  const Area area = LoadArea(testing::DemoYaml());
  const TopoMap& t = area.topo;
  const auto plan = PlanPath(t, t.FindNode("office_1"), t.FindNode("WC_1"));
  ASSERT_TRUE(plan.has_value());
  ASSERT_GE(plan->nodes.size(), 4u);
  BehaviorSelector sel(t, plan->nodes, plan->behaviors);
  int off = -1;
  for (size_t n = 0; n < t.nodes.size() && off < 0; ++n) {
    if (std::find(plan->nodes.begin(), plan->nodes.end(), static_cast<int>(n)) == plan->nodes.end())
      off = static_cast<int>(n);
  }
  EXPECT_EQ(sel.Select(plan->nodes[0]), static_cast<int>(plan->behaviors[0]));
  EXPECT_EQ(sel.Select(off), static_cast<int>(plan->behaviors[0]));  // off the plan: unchanged
  EXPECT_EQ(sel.Select(plan->nodes[2]), static_cast<int>(plan->behaviors[2]));
  EXPECT_EQ(sel.Select(off), static_cast<int>(plan->behaviors[2]));
  EXPECT_EQ(sel.Select(-1), static_cast<int>(plan->behaviors[2]));  // no estimate at all
  EXPECT_EQ(sel.last_valid_index(), 2);
  EXPECT_EQ(sel.Select(plan->nodes.back()), -1);  // the goal: nothing left to run
}

}  // namespace
}  // namespace gnbench
