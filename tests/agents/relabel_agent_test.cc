// Relabelling (DAgger) data collection.
#include "server/agents/relabel_agent.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "server/agents/builtin.h"
#include "server/agents/noisy_agent.h"
#include "server/area/bundle.h"
#include "server/area/tasks.h"
#include "server/eval/annotator.h"
#include "server/expert/expert_agent.h"
#include "tests/support/episodes.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

using testing::ConstantAgent;
using testing::DemoEval;

// The relabelling agent with a learner share of 0 is the noisy expert of plain data collection,
// step for step; a share outside [0, 1] is refused.
TEST_F(DemoEval, RelabelAgentWithoutTheLearnerIsTheNoisyExpert) {
  testing::Runner runner(scene_, area_);
  const std::vector<NavTask> tasks = AuthorsTasks(area_, testing::DemoTasks());
  NoisyAgent noisy(std::make_unique<ExpertAgent>());
  RelabelOptions none;
  none.learner_share = 0.0;
  RelabelAgent relabel(std::make_unique<ExpertAgent>(), std::make_unique<ExpertAgent>(), none);
  const EpisodeRecord a = runner.Run(tasks[1], noisy, 5), b = runner.Run(tasks[1], relabel, 5);
  ASSERT_GT(a.trace.size(), 10u);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (size_t i = 0; i < a.trace.size(); ++i) {
    ASSERT_EQ(a.trace[i].v, b.trace[i].v) << i;
    ASSERT_EQ(a.trace[i].w, b.trace[i].w) << i;
    ASSERT_EQ(noisy.labels()[i].v, relabel.labels()[i].v) << i;
    ASSERT_EQ(noisy.labels()[i].w, relabel.labels()[i].w) << i;
  }
  EXPECT_EQ(std::count(relabel.driven().begin(), relabel.driven().end(), true), 0);
  RelabelOptions bad;
  bad.learner_share = 1.5;
  EXPECT_THROW(RelabelAgent(std::make_unique<ExpertAgent>(), std::make_unique<ExpertAgent>(), bad),
               std::invalid_argument);
}

// Relabelling data collection (DAgger) with gtl as the learner: when the learner drives every
// block the robot goes exactly where gtl alone takes it, and every frame's label is what the expert
// says in the state the robot is in (a fresh expert replayed over the recorded poses).
TEST(Relabel, GtlDrivingIsGtlAndEveryLabelIsTheExperts) {
  const Area area = LoadArea(testing::DemoYaml());
  const auto scene = CompiledScene::Compile(area);
  const std::vector<NavTask> tasks = AuthorsTasks(area, testing::DemoTasks());
  EpisodeOptions ro;
  ro.keep_trace = true;
  testing::Runner runner(scene, area, ro);
  RelabelOptions all;
  all.learner_share = 1.0;
  int compared = 0, turned_back = 0;
  for (int t : {0, 5, 11}) {
    auto gtl = BuiltinAgents(DefaultModelsDir()).Make("gtl");
    RelabelAgent relabel(std::make_unique<ExpertAgent>(),
                         BuiltinAgents(DefaultModelsDir()).Make("gtl"), all);
    const EpisodeRecord a = runner.Run(tasks[t], *gtl, 3), b = runner.Run(tasks[t], relabel, 3);
    ASSERT_EQ(a.trace.size(), b.trace.size()) << "task " << t;
    EXPECT_EQ(a.outcome, b.outcome) << "task " << t;
    ExpertAgent replay;
    NodeAnnotator annotator(area);
    const ResolvedTask rt = ResolveTask(area, tasks[t]);
    EpisodeContext ctx;
    ctx.area = &area;
    ctx.plan = &rt.plan;
    ctx.start_pose = tasks[t].start;
    ctx.start_node = rt.start_node;
    ctx.annotator = &annotator;
    replay.Reset(ctx);
    for (size_t i = 0; i < a.trace.size(); ++i) {
      ASSERT_EQ(a.trace[i].pose.x, b.trace[i].pose.x) << "task " << t << " step " << i;
      ASSERT_EQ(a.trace[i].v, b.trace[i].v) << "task " << t << " step " << i;
      ASSERT_EQ(a.trace[i].w, b.trace[i].w) << "task " << t << " step " << i;
      EXPECT_EQ(a.trace[i].agent_behavior, b.trace[i].agent_behavior);
      Observation o;
      o.pose = b.trace[i].pose;
      const Action e = replay.Act(o);
      ASSERT_EQ(e.v, relabel.labels()[i].v) << "task " << t << " step " << i;
      ASSERT_EQ(e.w, relabel.labels()[i].w) << "task " << t << " step " << i;
      ++compared;
      turned_back += e.v == 0.0 && std::abs(e.w - b.trace[i].w) > 0.5;
    }
    EXPECT_EQ(std::count(relabel.driven().begin(), relabel.driven().end(), false), 0);
  }
  std::printf(
      "relabelled %d gtl-driven frames, %d of them labelled with a turn in place against gtl's "
      "command\n",
      compared, turned_back);
  EXPECT_GT(compared, 100);
}

}  // namespace
}  // namespace gnbench
