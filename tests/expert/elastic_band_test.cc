// The elastic band: endpoints fixed, resampled at its spacing, smoother than the lattice path, and
// its anchor weight deciding how far it may move.
#include "server/expert/elastic_band.h"

#include <gtest/gtest.h>

#include <cmath>

#include "server/area/bundle.h"
#include "server/area/planner.h"
#include "server/expert/lattice_search.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

double Bending(const std::vector<Eigen::Vector2d>& p) {
  double e = 0;
  for (size_t i = 1; i + 1 < p.size(); ++i) e += (p[i - 1] - 2 * p[i] + p[i + 1]).squaredNorm();
  return e;
}

// The lattice path resampled as the band resamples it.
std::vector<Eigen::Vector2d> Resampled(const std::vector<Eigen::Vector2d>& points, double spacing) {
  std::vector<Eigen::Vector2d> out{points[0]};
  for (size_t i = 1; i < points.size(); ++i) {
    const Eigen::Vector2d d = points[i] - points[i - 1];
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / spacing)));
    for (int k = 1; k <= n; ++k) out.push_back(points[i - 1] + d * (static_cast<double>(k) / n));
  }
  return out;
}

TEST(ElasticBand, SmoothsTheLatticePathOfTheDemoArea) {
  const Area area = LoadArea(testing::DemoYaml());
  const NodeAnnotator annotator(area);
  const Plan plan =
      *PlanPath(area.topo, area.topo.FindNode("office_1"), area.topo.FindNode("office_2"));
  const Eigen::Vector2d s = area.topo.nodes[plan.nodes[0]].world;
  PlanConsistentSearch search(area, annotator);
  const PathSearchResult r = search.Find(plan, {s.x(), s.y(), M_PI / 2});
  ASSERT_TRUE(r.found);
  const ElasticBandOptions o;
  const std::vector<Eigen::Vector2d> band = SmoothPath(area, r.points, o);
  const std::vector<Eigen::Vector2d> raw = Resampled(r.points, o.spacing);
  ASSERT_EQ(band.size(), raw.size());
  EXPECT_EQ(band.front(), r.points.front());
  EXPECT_EQ(band.back(), r.points.back());
  EXPECT_LT(Bending(band), 0.5 * Bending(raw));
  double max_move = 0, min_clear = 1e9;
  for (size_t i = 0; i < band.size(); ++i) {
    max_move = std::max(max_move, (band[i] - raw[i]).norm());
    min_clear = std::min(min_clear, area.ClearanceAt(band[i]));
  }
  EXPECT_GT(min_clear, 0.17);  // the robot's radius: the band never pulls the path into a wall
  // A stiffer anchor keeps the band closer to the lattice path.
  ElasticBandOptions stiff = o;
  stiff.anchor_weight = 10.0;
  const std::vector<Eigen::Vector2d> tight = SmoothPath(area, r.points, stiff);
  double tight_move = 0;
  for (size_t i = 0; i < tight.size(); ++i)
    tight_move = std::max(tight_move, (tight[i] - raw[i]).norm());
  EXPECT_LT(tight_move, max_move);
}

TEST(ElasticBand, ShortPathsComeBackAsTheyAre) {
  const Area area = LoadArea(testing::DemoYaml());
  const std::vector<Eigen::Vector2d> two = {{3.5, 3.8}, {3.5, 4.8}};
  EXPECT_EQ(SmoothPath(area, two), two);
}

}  // namespace
}  // namespace gnbench
