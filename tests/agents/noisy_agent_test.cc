// The paper's velocity-noise injection and the noisy expert's labels.
#include "server/agents/noisy_agent.h"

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

TEST(Noise, FollowsThePapersRecurrence) {
  VelocityNoise noise(42);
  // The same draws, by hand: n ~ N(0, 0.2) then N(0, 1) from the same engine, z <- 0.95 z + 0.05 n.
  std::mt19937_64 rng(42);
  std::normal_distribution<double> np(0.0, 0.2), nt(0.0, 1.0);
  double zp = 0, zt = 0;
  double sum_sq = 0;
  for (int i = 0; i < 2000; ++i) {
    const double a = np(rng), b = nt(rng);
    zp = 0.95 * zp + 0.05 * a;
    zt = 0.95 * zt + 0.05 * b;
    const auto [p, t] = noise.Next();
    ASSERT_DOUBLE_EQ(p, zp) << i;
    ASSERT_DOUBLE_EQ(t, zt) << i;
    sum_sq += t * t;
  }
  // Stationary variance of the AR(1): 0.05^2 / (1 - 0.95^2) * sigma^2 = 0.0256 for sigma 1.
  EXPECT_NEAR(sum_sq / 2000, 0.0256, 0.012);
  VelocityNoise again(42);
  EXPECT_EQ(again.Next(), VelocityNoise(42).Next());
}

TEST_F(DemoEval, NoisyExpertKeepsTheExpertsCommandAsLabel) {
  testing::Runner runner(scene_, area_);
  NoisyAgent noisy(std::make_unique<ExpertAgent>());
  const std::vector<NavTask> tasks = AuthorsTasks(area_, testing::DemoTasks());
  const EpisodeRecord r = runner.Run(tasks[0], noisy, 9);
  ASSERT_GT(r.trace.size(), 10u);
  VelocityNoise z(0x9e3779b97f4a7c15ULL ^ 9u);
  EXPECT_EQ(NoiseSeed(9), 0x9e3779b97f4a7c15ULL ^ 9u);
  ASSERT_GE(noisy.labels().size(), r.trace.size());
  for (size_t i = 0; i < r.trace.size(); ++i) {
    const auto [zp, zt] = z.Next();
    ASSERT_NEAR(r.trace[i].v - noisy.labels()[i].v, zp, 1e-12);
    ASSERT_NEAR(r.trace[i].w - noisy.labels()[i].w, zt, 1e-12);
  }
  EXPECT_EQ(noisy.name(), "expert+noise");
}

}  // namespace
}  // namespace gnbench
