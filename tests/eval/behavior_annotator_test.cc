// The paper's behaviour-annotation heuristics against the plan and on synthetic turns.
#include "server/eval/behavior_annotator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "server/area/bundle.h"
#include "server/expert/expert_agent.h"
#include "tests/support/episodes.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

using testing::ConstantAgent;
using testing::DemoEval;

double BehaviorAgreement(const Area& area, const std::vector<EpisodeRecord>& records, int* frames) {
  int agree = 0, total = 0;
  int confusion[kNumBehaviors][kNumBehaviors] = {};
  for (const EpisodeRecord& r : records) {
    if (r.outcome != Outcome::kSuccess) continue;
    std::vector<Pose2> poses;
    for (const StepRecord& s : r.trace) poses.push_back(s.pose);
    const std::vector<int> labels = AnnotateBehaviors(area, poses);
    for (size_t i = 0; i < labels.size(); ++i) {
      if (labels[i] < 0 || r.trace[i].true_behavior < 0) continue;
      ++total;
      agree += labels[i] == r.trace[i].true_behavior;
      ++confusion[r.trace[i].true_behavior][labels[i]];
    }
  }
  std::printf(
      "%s: plan behaviour (rows) vs heuristic label (columns), frames:\n      cf    fd    tl    tr "
      "    s\n",
      area.name.c_str());
  for (Behavior b : kAllBehaviors) {
    std::printf("%-3s", BehaviorName(b));
    for (Behavior c : kAllBehaviors)
      std::printf(" %5d", confusion[static_cast<int>(b)][static_cast<int>(c)]);
    std::printf("\n");
  }
  *frames = total;
  return total ? static_cast<double>(agree) / total : 0.0;
}

TEST_F(DemoEval, BehaviourHeuristicsAgreeWithThePlanOnExpertTrajectories) {
  const std::vector<NavTask> tasks = AuthorsTasks(area_, testing::DemoTasks());
  const auto records = RunSuite({&area_, scene_}, tasks, testing::Make<ExpertAgent>(), {});
  int frames = 0;
  const double agreement = BehaviorAgreement(area_, records, &frames);
  std::printf("demo: behaviour heuristics agree with the plan on %.1f%% of %d labelled frames\n",
              100 * agreement, frames);
  EXPECT_GT(frames, 1000);
  // The heuristics label a 2 m disc around each room transition by its turn, while the plan
  // switches behaviour at nodes a metre or so from the doors: they disagree in those margins (the
  // confusion printed above is turn-versus-cf at the edges of turns, never tl versus tr), so
  // agreement is well short of 100%. Measured: 58% on the demo, 61% on area_3.
  EXPECT_GE(agreement, 0.5);
}

TEST(BehaviourHeuristics, ExpertTrajectoriesOfArea3) {
  GNBENCH_REQUIRE_SHARED_MAPS();
  const Area area = LoadArea(testing::SharedYaml("area_3"));
  const auto scene = CompiledScene::Compile(area);
  std::vector<NavTask> tasks = AuthorsTasks(area, testing::SharedTasks("area_3"));
  tasks.resize(30);
  const auto records = RunSuite({&area, scene}, tasks, testing::Make<ExpertAgent>(), {});
  int frames = 0;
  const double agreement = BehaviorAgreement(area, records, &frames);
  std::printf("area_3: behaviour heuristics agree with the plan on %.1f%% of %d labelled frames\n",
              100 * agreement, frames);
  EXPECT_GE(agreement, 0.5);
}

TEST(BehaviourHeuristics, SyntheticTurnIntoARoom) {
  const Area area = LoadArea(testing::DemoYaml());
  // East along hallway_1 at y = 7, then a right turn south through office_2's door (x = 8.5).
  std::vector<Pose2> poses;
  for (double x = 5.0; x < 8.5; x += 0.1) poses.push_back({x, 7.0, 0.0});
  for (int k = 1; k <= 9; ++k) poses.push_back({8.5, 7.0, -k * M_PI / 18});
  for (double y = 6.9; y > 3.5; y -= 0.1) poses.push_back({8.5, y, -M_PI / 2});
  const std::vector<int> labels = AnnotateBehaviors(area, poses);
  EXPECT_EQ(labels.front(), static_cast<int>(Behavior::kCorridorFollow));
  EXPECT_EQ(labels.back(), -1);  // deep inside the room, far from the transition: nothing
  int tr = 0;
  for (int l : labels) tr += l == static_cast<int>(Behavior::kTurnRight);
  EXPECT_GT(tr, 20);
  // Out of the room: find door first, then a left turn out of the door towards the west.
  std::vector<Pose2> out;
  for (double y = 3.5; y < 6.9; y += 0.1) out.push_back({8.5, y, M_PI / 2});
  for (int k = 1; k <= 9; ++k) out.push_back({8.5, 7.0, M_PI / 2 + k * M_PI / 18});
  for (double x = 8.4; x > 5.0; x -= 0.1) out.push_back({x, 7.0, M_PI});
  const std::vector<int> l2 = AnnotateBehaviors(area, out);
  EXPECT_EQ(l2.front(), static_cast<int>(Behavior::kFindDoor));
  EXPECT_EQ(l2[out.size() / 2], static_cast<int>(Behavior::kTurnLeft));
  EXPECT_EQ(l2.back(), static_cast<int>(Behavior::kCorridorFollow));
}

}  // namespace
}  // namespace gnbench
