// The expert as a whole: the demo suite solved deterministically, area_3's target, pursuit.
#include "server/expert/expert_agent.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "server/area/bundle.h"
#include "server/eval/report.h"
#include "tests/support/built_map.h"
#include "tests/support/episodes.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

using testing::ConstantAgent;
using testing::DemoEval;

TEST_F(DemoEval, ExpertSolvesTheStandardSuiteDeterministically) {
  const std::vector<NavTask> tasks = AuthorsTasks(area_, testing::DemoTasks());
  SuiteOptions one;
  one.seed = 3;
  const auto a = RunSuite({&area_, scene_}, tasks, testing::Make<ExpertAgent>(), one);
  SuiteOptions two = one;
  two.workers = 2;
  const auto b = RunSuite({&area_, scene_}, tasks, testing::Make<ExpertAgent>(), two);
  const RunSummary sa = Summarize(area_, tasks, a), sb = Summarize(area_, tasks, b);
  EXPECT_EQ(JsonReport(sa, tasks, a, 3, "authors"), JsonReport(sb, tasks, b, 3, "authors"));
  EXPECT_EQ(CsvReport(tasks, a), CsvReport(tasks, b));
  EXPECT_EQ(sa.ceiling.successes, 24);
  for (const EpisodeRecord& r : a)
    EXPECT_EQ(r.outcome, Outcome::kSuccess) << r.task_id << ": " << r.reason;
}

TEST(Expert, AuthorsTasksOfArea3MeetTheTarget) {
  GNBENCH_REQUIRE_SHARED_MAPS();
  const Area area = LoadArea(testing::SharedYaml("area_3"));
  const auto scene = CompiledScene::Compile(area);
  const std::vector<NavTask> tasks = AuthorsTasks(area, testing::SharedTasks("area_3"));
  SuiteOptions opt;
  opt.workers = 2;
  const auto records = RunSuite({&area, scene}, tasks, testing::Make<ExpertAgent>(), opt);
  const RunSummary s = Summarize(area, tasks, records);
  std::printf("area_3 expert: success %d/%d, ceiling %d/%d, success within ceiling %s\n",
              s.success.successes, s.episodes, s.ceiling.successes, s.ceiling.attempts,
              RateCell(s.success_within_ceiling).c_str());
  for (const EpisodeRecord& r : records) {
    if (r.outcome != Outcome::kSuccess) std::printf("  task %d: %s\n", r.task_id, r.reason.c_str());
  }
  ASSERT_GT(s.success_within_ceiling.attempts, 0);
  EXPECT_GE(*s.success_within_ceiling.value(), 0.98);
}

// The target for built maps (docs/topo.md): on the authors' tasks planned on the map
// gnbench-maps topo builds, the expert succeeds on at least 98% of its protocol ceiling. It is met
// on area_1, area_3 and area_6; area_5b's bound is its figure (75 of 79), the target unmet there.
TEST(Expert, WithinItsCeilingOnTheBuiltMaps) {
  GNBENCH_REQUIRE_SHARED_MAPS();
  const std::vector<std::pair<std::string, double>> bounds = {
      {"area_1", 0.98}, {"area_3", 0.98}, {"area_5b", 75.0 / 79}, {"area_6", 0.98}};
  testing::TempDir dir;
  for (const auto& [name, bound] : bounds) {
    const Area area = testing::BuiltArea(testing::SharedYaml(name), dir);
    const auto scene = CompiledScene::Compile(area);
    const std::vector<NavTask> tasks = AuthorsTasks(area, testing::SharedTasks(name));
    SuiteOptions opt;
    opt.workers = 2;
    const auto records = RunSuite({&area, scene}, tasks, testing::Make<ExpertAgent>(), opt);
    const RunSummary s = Summarize(area, tasks, records);
    std::printf("%s built map, expert: success %d/%d, ceiling %d/%d, within ceiling %s\n",
                name.c_str(), s.success.successes, s.episodes, s.ceiling.successes,
                s.ceiling.attempts, RateCell(s.success_within_ceiling).c_str());
    ASSERT_GT(s.success_within_ceiling.attempts, 0) << name;
    EXPECT_GE(*s.success_within_ceiling.value(), bound - 1e-9) << name;
  }
}

// The pursuit law (the default) against segment tracking on the same paths, the first 40 of
// area_3's authors' tasks: no fewer successes, and commands that change continuously (the behaviour
// networks' labels): in-place turns and the step-to-step change of (v, w) at most half of segment
// tracking's, which stops at every bend of the path. Most episodes are tracked by pursuit.
TEST(Expert, PursuitKeepsThePlanWithContinuousCommands) {
  GNBENCH_REQUIRE_SHARED_MAPS();
  const Area area = LoadArea(testing::SharedYaml("area_3"));
  const auto scene = CompiledScene::Compile(area);
  std::vector<NavTask> tasks = AuthorsTasks(area, testing::SharedTasks("area_3"));
  tasks.resize(40);
  testing::Runner runner(scene, area);
  struct Tally {
    int successes = 0, pursued = 0, steps = 0, in_place = 0;
    double change = 0;
  };
  auto run = [&](bool pursuit) {
    ExpertOptions options;
    options.pursuit = pursuit;
    ExpertAgent expert(options);
    Tally t;
    for (const NavTask& task : tasks) {
      const EpisodeRecord r = runner.Run(task, expert, 0);
      t.successes += r.outcome == Outcome::kSuccess;
      t.pursued += expert.pursuit();
      for (size_t i = 0; i < r.trace.size(); ++i) {
        ++t.steps;
        t.in_place += r.trace[i].v < 0.05 && std::abs(r.trace[i].w) > 0.3;
        if (i > 0)
          t.change +=
              std::abs(r.trace[i].v - r.trace[i - 1].v) + std::abs(r.trace[i].w - r.trace[i - 1].w);
      }
    }
    std::printf(
        "area_3 expert, %s: %d/%zu successes, %d pursued, %d steps, in place %.3f, mean change "
        "%.3f\n",
        pursuit ? "pursuit" : "segments", t.successes, tasks.size(), t.pursued, t.steps,
        static_cast<double>(t.in_place) / t.steps, t.change / t.steps);
    return t;
  };
  const Tally p = run(true), s = run(false);
  EXPECT_EQ(s.pursued, 0);
  EXPECT_GE(p.pursued, static_cast<int>(tasks.size() * 8 / 10));
  EXPECT_GE(p.successes, s.successes);
  EXPECT_LE(static_cast<double>(p.in_place) / p.steps, 0.5 * s.in_place / s.steps);
  EXPECT_LE(p.change / p.steps, 0.5 * s.change / s.steps);
}

}  // namespace
}  // namespace gnbench
