// The plan-consistent lattice search on the demo area: every state of a found path keeps the
// annotator on the plan, the path ends on the goal, and a search that cannot keep the plan says so.
#include "server/expert/lattice_search.h"

#include <gtest/gtest.h>

#include <cmath>

#include "server/area/bundle.h"
#include "server/area/planner.h"
#include "server/area/tasks.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

class LatticeSearchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    area_ = LoadArea(testing::DemoYaml());
    annotator_ = std::make_unique<NodeAnnotator>(area_);
  }
  Plan PlanOf(const char* from, const char* to) const {
    return *PlanPath(area_.topo, area_.topo.FindNode(from), area_.topo.FindNode(to));
  }
  Pose2 At(const char* node, double yaw) const {
    const Eigen::Vector2d w = area_.topo.nodes[area_.topo.FindNode(node)].world;
    return {w.x(), w.y(), yaw};
  }
  Area area_;
  std::unique_ptr<NodeAnnotator> annotator_;
};

TEST_F(LatticeSearchTest, EveryStateOfTheFoundPathIsOnThePlan) {
  const Plan plan = PlanOf("office_1", "office_2");
  ASSERT_GE(plan.nodes.size(), 4u);
  std::vector<bool> on_plan(area_.topo.nodes.size(), false);
  for (int n : plan.nodes) on_plan[n] = true;
  PlanConsistentSearch search(area_, *annotator_);
  const PathSearchResult r = search.Find(plan, At("office_1", M_PI / 2));
  ASSERT_TRUE(r.found);
  EXPECT_TRUE(r.robust);  // the demo's corridors are wide: the heading margin holds
  ASSERT_EQ(r.points.size(), r.headings.size());
  ASSERT_EQ(r.points.size(), r.turns.size());
  for (size_t i = 0; i < r.points.size(); ++i) {
    const int n = annotator_->Annotate({r.points[i].x(), r.points[i].y(), r.headings[i]});
    EXPECT_TRUE(n < 0 || on_plan[n])
        << "point " << i << " is annotated off the plan: " << area_.topo.nodes[n].name;
    EXPECT_GE(area_.ClearanceAt(r.points[i]), PathSearchOptions{}.clearance - 0.05)
        << "point " << i;
    if (i > 0) {  // lattice moves: at most a knight's move of 0.1 m cells apart
      EXPECT_LE((r.points[i] - r.points[i - 1]).norm(), std::hypot(2, 1) * 0.1 + 1e-9) << i;
    }
  }
  EXPECT_EQ(annotator_->Annotate({r.points.back().x(), r.points.back().y(), r.headings.back()}),
            plan.nodes.back());
  EXPECT_GT(r.expansions, 0);
  // The same search object answers again the same way (its caches do not change the answer).
  const PathSearchResult again = search.Find(plan, At("office_1", M_PI / 2));
  EXPECT_EQ(again.points, r.points);
}

TEST_F(LatticeSearchTest, TheNeighbourRuleAlsoFindsAPath) {
  const Plan plan = PlanOf("office_1", "office_2");
  PathSearchOptions o;
  o.neighbour_rule = true;
  PlanConsistentSearch search(area_, *annotator_, o);
  const PathSearchResult r = search.Find(plan, At("office_1", M_PI / 2));
  ASSERT_TRUE(r.found);
  int labelled = plan.nodes.front();
  for (size_t i = 0; i < r.points.size(); ++i) {
    const int n = annotator_->AnnotateWithNeighbourRule(
        {r.points[i].x(), r.points[i].y(), r.headings[i]}, labelled);
    if (n >= 0) {
      EXPECT_NE(std::find(plan.nodes.begin(), plan.nodes.end(), n), plan.nodes.end()) << i;
      labelled = n;
    }
  }
  EXPECT_EQ(labelled, plan.nodes.back());
}

TEST_F(LatticeSearchTest, NoPathWhenTheSearchCannotKeepThePlan) {
  const Plan plan = PlanOf("office_1", "office_2");
  PathSearchOptions few;
  few.max_expansions = 10;  // gives up long before the goal
  PlanConsistentSearch limited(area_, *annotator_, few);
  const PathSearchResult r = limited.Find(plan, At("office_1", M_PI / 2));
  EXPECT_FALSE(r.found);
  EXPECT_TRUE(r.points.empty());
  // A start with no free lattice point near it (inside the west wall) finds nothing and expands
  // nothing.
  PlanConsistentSearch search(area_, *annotator_);
  const PathSearchResult w = search.Find(plan, {0.05, 7.0, 0.0});
  EXPECT_FALSE(w.found);
  EXPECT_EQ(w.expansions, 0);
}

TEST(LatticeSearch, HeadingsAreTheSixteenLatticeDirections) {
  EXPECT_DOUBLE_EQ(PlanConsistentSearch::HeadingOf(0), 0.0);
  EXPECT_DOUBLE_EQ(PlanConsistentSearch::HeadingOf(4), M_PI / 2);
  EXPECT_DOUBLE_EQ(PlanConsistentSearch::HeadingOf(8), M_PI);
  EXPECT_DOUBLE_EQ(PlanConsistentSearch::HeadingOf(2), M_PI / 4);
  EXPECT_NEAR(PlanConsistentSearch::HeadingOf(1), std::atan2(1, 2), 1e-15);
  for (int k = 1; k < PlanConsistentSearch::kHeadings; ++k) {
    EXPECT_GT(
        WrapAngle(PlanConsistentSearch::HeadingOf(k) - PlanConsistentSearch::HeadingOf(k - 1)), 0)
        << k;
  }
}

}  // namespace
}  // namespace gnbench
