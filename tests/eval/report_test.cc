// Table I metrics and the reports of hand-made episodes.
#include "server/eval/report.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "server/area/bundle.h"
#include "tests/support/episodes.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

using testing::ConstantAgent;
using testing::DemoEval;

TEST_F(DemoEval, MetricsOfSyntheticEpisodes) {
  // Three hand-made records: a success (I), a deviation after two of four edges (I), and a task
  // without a plan, which counts as a failed attempt (one denominator: every task). Hand-computed
  // Table I cells follow: SR 1/3, PC (1 + 0.6 + 0) / 3.
  std::vector<NavTask> tasks(3);
  std::vector<EpisodeRecord> recs(3);
  const TopoMap& t = area_.topo;
  auto edge = [&](const char* a, const char* b) { return t.FindEdge(N(a), N(b)); };
  recs[0].outcome = Outcome::kSuccess;
  recs[0].plan_completion = 1.0;
  recs[0].difficulty = Difficulty::kI;
  recs[0].edges = {{edge("office_1", "office_1_door"), Behavior::kFindDoor, true, true},
                   {edge("office_1_door", "hallway_1-2r"), Behavior::kTurnRight, true, true}};
  recs[0].trace = {{0, {}, 0, 0, -1, 0, 1, 1}, {1, {}, 0, 0, -1, 1, 0, 3}};  // fd right, tr wrong
  recs[1].outcome = Outcome::kDeviation;
  recs[1].plan_completion = 0.6;
  recs[1].difficulty = Difficulty::kI;
  recs[1].edges = {{edge("office_2", "office_2_door"), Behavior::kFindDoor, true, true},
                   {edge("office_2_door", "hallway_1-4r"), Behavior::kTurnRight, true, true},
                   {edge("hallway_1-4r", "hallway_1-5r"), Behavior::kCorridorFollow, true, false},
                   {edge("hallway_1-5r", "hallway_2-1u"), Behavior::kTurnLeft, false, false}};
  recs[2].outcome = Outcome::kNoPlan;
  for (auto& r : recs) r.agent = "synthetic";
  const RunSummary s = Summarize(area_, tasks, recs);
  EXPECT_EQ(s.episodes, 2);
  EXPECT_EQ(RateCell(s.per_behavior[static_cast<int>(Behavior::kFindDoor)]), "100.0 (2)");
  EXPECT_EQ(RateCell(s.per_behavior[static_cast<int>(Behavior::kTurnRight)]), "100.0 (2)");
  EXPECT_EQ(RateCell(s.per_behavior[static_cast<int>(Behavior::kCorridorFollow)]), "0.0 (1)");
  EXPECT_EQ(RateCell(s.per_behavior[static_cast<int>(Behavior::kTurnLeft)]), "- (0)");
  EXPECT_EQ(RateCell(s.per_behavior[static_cast<int>(Behavior::kStraight)]), "- (0)");
  EXPECT_EQ(s.not_run, 1);
  EXPECT_NEAR(*s.success.value(), 1.0 / 3, 1e-12);
  EXPECT_NEAR(*s.plan_completion(), 1.6 / 3, 1e-12);
  EXPECT_NEAR(*s.per_difficulty[0].completion(), 1.6 / 3, 1e-12);
  EXPECT_FALSE(s.per_difficulty[1].success.value().has_value());
  EXPECT_EQ(RateCell(s.prediction[static_cast<int>(Behavior::kFindDoor)]), "100.0 (1)");
  EXPECT_EQ(RateCell(s.prediction[static_cast<int>(Behavior::kTurnRight)]), "0.0 (1)");
  EXPECT_EQ(RateCell(s.turns_out_of_rooms), "100.0 (2)");
  const std::string md = MarkdownReport(s, tasks, recs);
  EXPECT_NE(md.find("| demo | synthetic | 0.0 (1) | 100.0 (2) | 100.0 (2) | - (0) | - (0) | 33.3 / "
                    "53.3 | - / - | - / - | 33.3 / 53.3 |"),
            std::string::npos)
      << md;
  const auto j = nlohmann::json::parse(JsonReport(s, tasks, recs, 7, "synthetic"));
  EXPECT_DOUBLE_EQ(j["summary"]["success_rate"].get<double>(), 1.0 / 3);
  EXPECT_DOUBLE_EQ(j["summary"]["plan_completion"].get<double>(), 1.6 / 3);
  EXPECT_TRUE(j["summary"]["protocol_ceiling"].is_null());
  EXPECT_EQ(j["summary"]["episodes"], 2);
  EXPECT_TRUE(j["per_behavior"]["tl"]["rate"].is_null());
}

}  // namespace
}  // namespace gnbench
