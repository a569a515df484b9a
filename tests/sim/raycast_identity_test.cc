// RayCastRenderer against the per-pixel oracle, bit for bit: the renderer's speed-ups (tiles,
// tables per row and per height, a kept buffer) must not change a single depth.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "server/area/bundle.h"
#include "server/sim/depth_renderer.h"
#include "server/sim/robot.h"
#include "tests/sim/raycast_reference.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

// Seeded poses where the camera is clear, rendered by both at `camera`; returns the differing
// pixels (compared as bits).
size_t Differences(const Area& area, const CameraSpec& camera, int poses, unsigned seed) {
  const auto scene = CompiledScene::Compile(area);
  RayCastRenderer fast(scene, camera);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> row(0, area.rows - 1), col(0, area.cols - 1);
  std::uniform_real_distribution<double> yaw(-4.0, 4.0);
  DepthImage a, b;
  size_t differ = 0;
  for (int done = 0; done < poses;) {
    const int r = row(rng), c = col(rng);
    if (area.clearance.at(r, c) < RobotSpec::kRadius) continue;
    const Eigen::Vector2d w = area.PixelToWorld(r, c);
    const Pose2 p{w.x(), w.y(), yaw(rng)};
    fast.Render(p, a);
    testing::ReferenceRayCast(scene->geometry(), camera, p, b);
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    for (size_t i = 0; i < a.depth.size(); ++i)
      differ += std::memcmp(&a.depth[i], &b.depth[i], sizeof(float)) != 0;
    ++done;
  }
  return differ;
}

TEST(RayCastIdentity, DemoAtEveryCameraSizeTheAgentsUse) {
  const Area area = LoadArea(testing::DemoYaml());
  for (auto [w, h] : {std::pair{320, 240}, {80, 60}, {17, 5}, {1, 1}}) {
    CameraSpec k;
    k.width = w;
    k.height = h;
    EXPECT_EQ(Differences(area, k, 60, 11), 0u) << w << "x" << h;
  }
  CameraSpec wide;
  wide.hfov_deg = 90;
  wide.clip = 8;
  EXPECT_EQ(Differences(area, wide, 30, 12), 0u);
}

TEST(RayCastIdentity, SharedAreas) {
  GNBENCH_REQUIRE_SHARED_MAPS();
  for (const char* name : {"area_1", "area_3", "area_5b", "area_6"}) {
    EXPECT_EQ(Differences(LoadArea(testing::SharedYaml(name)), CameraSpec{}, 40, 13), 0u) << name;
  }
}

}  // namespace
}  // namespace gnbench
