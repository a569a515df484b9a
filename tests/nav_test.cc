// The GTL agent with the committed compact behaviour networks: it follows the plan's behaviours
// exactly (ground-truth localisation), keeps the success the committed weights measured on the
// demo area's standard suite, and a models folder without networks is refused naming the file.
#include <gtest/gtest.h>

#include "server/area/bundle.h"
#include "server/eval/report.h"
#include "server/eval/suite.h"
#include "server/nav/gtl_agent.h"
#include "tests/test_support.h"

namespace gnbench {
namespace {

TEST(Gtl, DemoSuiteWithTheCommittedNetworks) {
  RegisterNavAgents();
  const Area area = LoadArea(testing::DemoYaml());
  const std::vector<NavTask> tasks = AuthorsTasks(area, testing::DemoTasks());
  SuiteOptions o;
  o.workers = 2;
  o.seed = 0;
  const auto records = RunSuite(area, CompiledScene::Compile(area), tasks, "gtl", o);
  const RunSummary s = Summarize(area, tasks, records);
  ASSERT_EQ(s.episodes, 24);
  std::printf("gtl on demo: success %d/%d, plan completion %.3f\n", s.success.successes, s.success.attempts,
              *s.plan_completion());
  // Ground-truth localisation: the behaviour it runs is the plan's at every step.
  ASSERT_TRUE(s.has_prediction);
  for (int b = 0; b < kNumBehaviors; ++b) {
    EXPECT_EQ(s.prediction[b].successes, s.prediction[b].attempts) << "behaviour " << b;
  }
  // A regression guard for the committed weights, the C++ inference and the agent together, not
  // the target (every goal of the suite): models/compact measured 10 of 24 successes and
  // 70% plan completion here (README, "Learned behaviours"); untrained or mis-wired networks
  // reach none (they drive into the first wall).
  EXPECT_GE(s.success.successes, 8);
  EXPECT_GE(*s.plan_completion(), 0.6);
}

TEST(Gtl, AModelsFolderWithoutNetworksIsRefusedNamingTheFile) {
  testing::TempDir tmp;
  try {
    BehaviorNets::Load(tmp.path().string());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(tmp.path().string() + "/cf.gnw: cannot read"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gnbench
