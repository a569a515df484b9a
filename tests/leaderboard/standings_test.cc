// The standings' statistics against independent values (Python's exact integers for the sign
// test, the closed form for Wilson's interval) and the ranking's order, ties and comparisons.
#include "server/leaderboard/standings.h"

#include <gtest/gtest.h>

namespace gnbench {
namespace {

TEST(Standings, SignTestMatchesCompareReports) {
  // scripts/compare_reports' sign_test, computed with Python's exact integers.
  EXPECT_DOUBLE_EQ(SignTestP(10, 0), 0.001953125);
  EXPECT_DOUBLE_EQ(SignTestP(0, 10), 0.001953125);
  EXPECT_NEAR(SignTestP(11, 2), 0.0224609375, 1e-12);
  EXPECT_NEAR(SignTestP(30, 12), 0.007915897334896727, 1e-12);
  EXPECT_NEAR(SignTestP(400, 350), 0.07350777405843545, 1e-10);
  EXPECT_EQ(SignTestP(5, 5), 1.0);
  EXPECT_EQ(SignTestP(0, 0), 1.0);
}

TEST(Standings, WilsonInterval) {
  auto [lo, hi] = WilsonInterval(14, 24);
  EXPECT_NEAR(lo, 0.3883466586522876, 1e-12);
  EXPECT_NEAR(hi, 0.7553239739018824, 1e-12);
  std::tie(lo, hi) = WilsonInterval(0, 10);
  EXPECT_EQ(lo, 0.0);
  EXPECT_NEAR(hi, 0.2775327998628892, 1e-12);
  std::tie(lo, hi) = WilsonInterval(10, 10);
  EXPECT_NEAR(lo, 0.7224672001371107, 1e-12);
  EXPECT_LE(hi, 1.0);
  std::tie(lo, hi) = WilsonInterval(0, 0);
  EXPECT_EQ(lo, 0.0);
  EXPECT_EQ(hi, 0.0);
}

// A finished job of `outcomes` (1 success) with the given plan completion, created at `t`.
std::pair<proto::JobInfo, proto::Score> Entry(const std::string& id, const std::string& outcomes,
                                              double completion, int64_t t) {
  proto::JobReport report;
  report.mutable_job()->set_id(id);
  report.mutable_job()->set_total(static_cast<int>(outcomes.size()));
  report.mutable_job()->set_created_unix(t);
  int k = 0;
  std::vector<proto::EpisodeResult> episodes;
  for (size_t i = 0; i < outcomes.size(); ++i) {
    proto::EpisodeResult e;
    e.set_index(static_cast<int>(i));
    e.set_outcome(outcomes[i] == '1' ? "success" : "collision");
    k += outcomes[i] == '1';
    episodes.push_back(e);
  }
  report.mutable_success()->set_successes(k);
  report.mutable_success()->set_attempts(static_cast<int>(outcomes.size()));
  report.mutable_success()->set_rate(static_cast<double>(k) / outcomes.size());
  proto::AreaReport* a = report.add_areas();
  a->set_area("demo");
  a->set_tasks(static_cast<int>(outcomes.size()));
  *a->mutable_success() = report.success();
  a->set_plan_completion(completion);
  (*a->mutable_per_behavior())["cf"].set_attempts(4);
  (*a->mutable_per_behavior())["cf"].set_successes(3);
  (*a->mutable_failures())["collision"] = static_cast<int>(outcomes.size()) - k;
  return {report.job(), ScoreOf(report, episodes)};
}

TEST(Standings, ScoreKeepsTheReportsCellsAndTheOutcomesByIndex) {
  const auto [job, s] = Entry("a", "1101", 0.8, 1);
  EXPECT_EQ(s.success().successes(), 3);
  EXPECT_EQ(s.success().attempts(), 4);
  EXPECT_DOUBLE_EQ(s.plan_completion(), 0.8);
  EXPECT_EQ(s.per_area().at("demo").successes(), 3);
  EXPECT_EQ(s.per_behavior().at("cf").attempts(), 4);
  EXPECT_EQ(s.failures().at("collision"), 1);
  EXPECT_EQ(s.outcomes(), std::string("\1\1\0\1", 4));
  const auto [lo, hi] = WilsonInterval(3, 4);
  EXPECT_EQ(s.wilson_low(), lo);
  EXPECT_EQ(s.wilson_high(), hi);
}

TEST(Standings, RanksBySuccessThenCompletionThenAgeWithPairedComparisons) {
  const std::string ten_ones(10, '1'), ten_zeros(10, '0');
  std::vector<std::pair<proto::JobInfo, proto::Score>> entries = {
      Entry("low", ten_zeros + ten_zeros, 0.5, 1),
      Entry("high", ten_ones + ten_ones, 0.9, 5),
      Entry("mid-late", ten_ones + ten_zeros, 0.7, 4),
      Entry("mid-early", ten_ones + ten_zeros, 0.7, 3),
      Entry("mid-better-completion", ten_zeros + ten_ones, 0.75, 9),
  };
  const std::vector<proto::StandingRow> rows = Rank(entries);
  ASSERT_EQ(rows.size(), 5u);
  std::vector<std::string> order;
  for (const auto& r : rows) order.push_back(r.job().id());
  EXPECT_EQ(order, (std::vector<std::string>{"high", "mid-better-completion", "mid-early",
                                             "mid-late", "low"}));
  EXPECT_EQ(rows[0].rank(), 1);
  EXPECT_EQ(rows[1].rank(), 2);
  EXPECT_EQ(rows[2].rank(), 3);
  EXPECT_EQ(rows[3].rank(), 3) << "equal scores share a rank";
  EXPECT_EQ(rows[4].rank(), 5);
  // high solves 10 episodes that the next does not, and fails none it solves: p = 2/2^10.
  EXPECT_EQ(rows[0].only_this(), 10);
  EXPECT_EQ(rows[0].only_next(), 0);
  EXPECT_DOUBLE_EQ(rows[0].sign_test_p(), 0.001953125);
  EXPECT_TRUE(rows[0].better_than_next());
  // Same success on different episodes: 10 against 10, not beyond chance.
  EXPECT_EQ(rows[1].only_this(), 10);
  EXPECT_EQ(rows[1].only_next(), 10);
  EXPECT_FALSE(rows[1].better_than_next());
  EXPECT_FALSE(rows[2].better_than_next());
  EXPECT_TRUE(rows[3].better_than_next());
  EXPECT_FALSE(rows[4].has_sign_test_p()) << "the last row has nobody below it";
}

}  // namespace
}  // namespace gnbench
