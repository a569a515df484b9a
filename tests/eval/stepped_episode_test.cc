// The episode's named stages, driven from outside the executor: the same task, seed and commands
// give the very record EpisodeExecutor::Run gives, and the stages refuse to run out of order.
#include "server/eval/stepped_episode.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "server/expert/expert_agent.h"
#include "tests/support/episodes.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

using testing::DemoEval;

// Drives the stages with an agent, as a caller without the executor's loop would (the Python
// environment): its own observation size, its own loop.
EpisodeRecord DriveStages(EpisodeExecutor& executor, const AreaScene& where, const NavTask& task,
                          Agent& agent, unsigned seed, const EpisodeOptions& options) {
  SteppedEpisode episode(executor, where, task, agent.needs(), agent.name(), seed, options);
  if (episode.done()) {
    episode.Begin();
    return episode.Finish();
  }
  agent.Reset(episode.context());
  const auto* f = dynamic_cast<const PlanFeasibility*>(&agent);
  episode.Begin(f ? f->consistent_path_exists() : std::nullopt);
  while (!episode.done()) {
    const Observation& obs = episode.Observe();
    EXPECT_EQ(&episode.Observe(), &obs);  // observing twice in a step renders once
    episode.Apply(agent.Act(obs));
  }
  return episode.Finish();
}

void ExpectSameRecord(const EpisodeRecord& a, const EpisodeRecord& b) {
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.path_length, b.path_length);
  EXPECT_EQ(a.sim_time, b.sim_time);
  EXPECT_EQ(a.plan_completion, b.plan_completion);
  EXPECT_EQ(a.max_index, b.max_index);
  EXPECT_EQ(a.end_node, b.end_node);
  EXPECT_EQ(a.consistent_path, b.consistent_path);
  ASSERT_EQ(a.end_pose.has_value(), b.end_pose.has_value());
  if (a.end_pose) {
    EXPECT_EQ(a.end_pose->x, b.end_pose->x);
    EXPECT_EQ(a.end_pose->yaw, b.end_pose->yaw);
  }
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (size_t k = 0; k < a.trace.size(); ++k) {
    ASSERT_EQ(a.trace[k].pose.x, b.trace[k].pose.x) << k;
    ASSERT_EQ(a.trace[k].pose.y, b.trace[k].pose.y) << k;
    ASSERT_EQ(a.trace[k].pose.yaw, b.trace[k].pose.yaw) << k;
    ASSERT_EQ(a.trace[k].v, b.trace[k].v) << k;
    ASSERT_EQ(a.trace[k].node, b.trace[k].node) << k;
    ASSERT_EQ(a.trace[k].plan_index, b.trace[k].plan_index) << k;
  }
}

// The expert on the demo area's tasks under a protocol of each kind: the stages driven from
// outside give Run's records exactly, successes and failures alike.
TEST_F(DemoEval, DrivenStagesGiveRunsRecords) {
  const std::vector<NavTask> tasks = AuthorsTasks(area_, testing::DemoTasks());
  const AreaScene where{&area_, scene_};
  int successes = 0;
  for (auto protocol : {EpisodeOptions::Protocol::kAuthors, EpisodeOptions::Protocol::kGnbench}) {
    EpisodeOptions o;
    o.protocol = protocol;
    EpisodeExecutor run_executor, stage_executor;
    for (size_t i = 0; i < tasks.size(); i += 3) {
      ExpertAgent a, b;
      const EpisodeRecord by_run = run_executor.Run(where, tasks[i], a, EpisodeSeed(0, i), o);
      const EpisodeRecord by_stages =
          DriveStages(stage_executor, where, tasks[i], b, EpisodeSeed(0, i), o);
      SCOPED_TRACE(ProtocolName(protocol) + std::string(" task ") + std::to_string(i));
      ExpectSameRecord(by_run, by_stages);
      successes += by_run.outcome == Outcome::kSuccess;
    }
  }
  EXPECT_GE(successes, 10);  // the expert succeeds: the comparison covers whole episodes
}

// A caller's own commands: the episode ends by the judge's rules, at the step they cause.
TEST_F(DemoEval, CommandsFromOutsideAreJudgedLikeAnAgents) {
  EpisodeExecutor executor;
  const AreaScene where{&area_, scene_};
  AgentNeeds needs;
  needs.depth = true;
  needs.depth_width = 80;
  needs.depth_height = 60;
  SteppedEpisode north(executor, where, Task({"office_1", "office_1_door"}, {3.5, 3.8, M_PI / 2}),
                       needs, "outside", 1, {});
  EXPECT_THROW(north.Observe(), std::logic_error);  // Begin first
  north.Begin();
  const Observation& obs = north.Observe();
  ASSERT_NE(obs.depth, nullptr);
  EXPECT_EQ(obs.depth->width, 80);
  EXPECT_EQ(obs.depth->height, 60);
  EXPECT_FALSE(obs.pose.has_value());  // nothing privileged was asked for
  EXPECT_EQ(obs.node, -1);
  EXPECT_THROW(north.Finish(), std::logic_error);  // not done
  int steps = 0;
  while (!north.done() && steps < 100) {
    Action a;
    a.v = 0.5;
    north.Apply(a);
    ++steps;
  }
  EXPECT_EQ(north.record().outcome, Outcome::kSuccess) << north.record().reason;
  EXPECT_EQ(north.step(), steps);
  EXPECT_EQ(north.max_index(), 1);
  EXPECT_THROW(north.Apply({}), std::logic_error);  // after the end
  const EpisodeRecord r = north.Finish();
  EXPECT_EQ(r.steps, steps);
  EXPECT_EQ(r.agent, "outside");

  SteppedEpisode nan(executor, where, Task({"office_1", "office_1_door"}, {3.5, 3.8, 0}), {}, "x",
                     1, {});
  nan.Begin();
  Action bad;
  bad.v = std::numeric_limits<double>::infinity();
  nan.Apply(bad);
  EXPECT_TRUE(nan.done());
  EXPECT_EQ(nan.Finish().reason, "invalid action: v = inf, w = 0 (not finite)");
}

TEST_F(DemoEval, ATaskThatCannotRunIsDoneAtItsSetUp) {
  EpisodeExecutor executor;
  NavTask bad = Task({"office_1", "office_99"}, {3.5, 3.8, 0});
  SteppedEpisode episode(executor, {&area_, scene_}, bad, {}, "x", 1, {});
  EXPECT_TRUE(episode.done());
  EXPECT_EQ(episode.record().outcome, Outcome::kInvalid);
  EXPECT_NE(episode.record().reason.find("unknown node 'office_99'"), std::string::npos);
  const EpisodeRecord r = episode.Finish();
  EXPECT_EQ(r.steps, 0);
  EXPECT_FALSE(r.end_pose.has_value());
  EpisodeOptions negative;
  negative.max_steps = -1;
  EXPECT_THROW(SteppedEpisode(executor, {&area_, scene_}, bad, {}, "x", 1, negative),
               std::invalid_argument);
}

}  // namespace
}  // namespace gnbench
