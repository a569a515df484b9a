// Depth rendering: analytic accuracy in a generated room, the fast path against MuJoCo's OSMesa
// rendering, threads, resolutions, encodings and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <thread>

#include "server/area/bundle.h"
#include "server/area/depth_colour.h"
#include "server/sim/depth_renderer.h"
#include "server/sim/robot.h"
#include "server/sim/sim.h"
#include "tests/sim/test_room.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

// Analytic z-depth of pixel (u, v) for a camera at (7.475, 4.475, 0.45) looking along +x.
double Analytic(const CameraSpec& k, int u, int v) {
  const double a = k.ray_right(u), s = k.ray_up(v), hc = RobotSpec::kCameraHeight;
  double z = 3.0;                                      // east wall (x = 10.475)
  if (std::abs(a) * 3.0 > 4.0) z = 4.0 / std::abs(a);  // side walls (y = 0.475, 8.475)
  // The block's front face at z = 1.5, lateral extent -0.5 .. +0.5 (y 3.975..4.975 vs 4.475).
  if (std::abs(a) * 1.5 <= 0.5 && hc + s * 1.5 >= 0 && hc + s * 1.5 <= 0.8) z = std::min(z, 1.5);
  if (s < 0) z = std::min(z, hc / -s);         // floor
  if (s > 0) z = std::min(z, (3.0 - hc) / s);  // ceiling
  return std::min(z, k.clip);
}

void CheckAnalytic(DepthRenderer& r, const CameraSpec& k) {
  const Pose2 robot{7.475 - RobotSpec::kCameraForward, 4.475, 0.0};
  DepthImage img;
  r.Render(robot, img);
  ASSERT_EQ(img.width, k.width);
  ASSERT_EQ(img.height, k.height);
  size_t good = 0;
  double worst = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const double e = std::abs(img.at(u, v) - Analytic(k, u, v));
      good += e <= 0.01;
      worst = std::max(worst, e);
    }
  }
  // Known pixels exactly: the centre (far wall, 3 m), the block, the floor, a side wall.
  EXPECT_NEAR(img.at(k.width / 2, k.height / 2 - k.height / 8), 3.0, 0.01);
  EXPECT_NEAR(img.at(k.width / 2, k.height / 2 + 2), 1.5, 0.01);
  EXPECT_NEAR(img.at(k.width / 2, k.height - 1), Analytic(k, k.width / 2, k.height - 1), 0.01);
  EXPECT_NEAR(img.at(0, k.height / 2), 4.0 / std::abs(k.ray_right(0)), 0.01);
  // Every pixel but those exactly on an edge between two surfaces.
  EXPECT_GE(static_cast<double>(good) / (k.width * k.height), 0.995) << "worst error " << worst;
}

TEST(DepthAccuracy, FastPathMatchesTheAnalyticRoom) {
  const auto scene = CompiledScene::Compile(testing::MakeRoom());
  RayCastRenderer r(scene);
  CheckAnalytic(r, r.camera());
}

TEST(DepthAccuracy, OsmesaMatchesTheAnalyticRoom) {
  const auto scene = CompiledScene::Compile(testing::MakeRoom());
  OsmesaRenderer r(scene);
  CheckAnalytic(r, r.camera());
}

TEST(DepthAccuracy, OtherResolutionsAndClip) {
  CameraSpec k;
  k.width = 160;
  k.height = 120;
  const auto scene = CompiledScene::Compile(testing::MakeRoom(), {}, k);
  RayCastRenderer fast(scene, k);
  CheckAnalytic(fast, k);
  OsmesaRenderer ref(scene, k);
  CheckAnalytic(ref, k);
  // Looking along the 10 m diagonal: nothing is nearer than the clip distance at the centre.
  DepthImage img;
  fast.Render({1.0, 1.0, std::atan2(7.0, 9.0)}, img);
  EXPECT_FLOAT_EQ(img.at(k.width / 2, k.height / 2), 3.5f);
  float mx = 0;
  for (float d : img.depth) mx = std::max(mx, d);
  EXPECT_FLOAT_EQ(mx, 3.5f);
}

double Agreement(const Area& area, int poses, unsigned seed) {
  const auto scene = CompiledScene::Compile(area);
  RayCastRenderer fast(scene);
  OsmesaRenderer ref(scene);
  Sim sim(scene);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> row(0, area.rows - 1), col(0, area.cols - 1);
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI);
  size_t agree = 0, total = 0;
  int done = 0;
  DepthImage a, b;
  while (done < poses) {
    const int r = row(rng), c = col(rng);
    if (area.clearance.at(r, c) < 0.3) continue;
    const Eigen::Vector2d w = area.PixelToWorld(r, c);
    const Pose2 p{w.x(), w.y(), yaw(rng)};
    fast.Render(p, a);
    ref.Render(p, b);
    for (size_t i = 0; i < a.depth.size(); ++i) agree += std::abs(a.depth[i] - b.depth[i]) <= 0.01f;
    total += a.depth.size();
    ++done;
  }
  return static_cast<double>(agree) / total;
}

TEST(FastPath, AgreesWithOsmesaOnTheDemo) {
  const double f = Agreement(LoadArea(testing::DemoYaml()), 40, 5);
  std::printf("demo: %.4f%% of pixels within 1 cm\n", 100 * f);
  EXPECT_GE(f, 0.995);
}

TEST(FastPath, AgreesWithOsmesaOnArea3) {
  GNBENCH_REQUIRE_SHARED_MAPS();
  const double f = Agreement(LoadArea(testing::SharedYaml("area_3")), 40, 6);
  std::printf("area_3: %.4f%% of pixels within 1 cm\n", 100 * f);
  EXPECT_GE(f, 0.995);
}

TEST(Threads, EachThreadsOwnContextRendersTheSameImages) {
  const auto scene = CompiledScene::Compile(LoadArea(testing::DemoYaml()));
  const std::vector<Pose2> poses = {
      {3.5, 3.8, 1.57}, {8.0, 7.0, 0.0}, {12.0, 11.0, -1.57}, {20.0, 3.5, 2.0}};
  std::vector<DepthImage> single(poses.size());
  {
    OsmesaRenderer r(scene);
    for (size_t i = 0; i < poses.size(); ++i) r.Render(poses[i], single[i]);
  }
  std::vector<std::vector<DepthImage>> out(3, std::vector<DepthImage>(poses.size()));
  std::vector<std::vector<DepthImage>> fast_out(3, std::vector<DepthImage>(poses.size()));
  std::vector<std::thread> threads;
  for (int t = 0; t < 3; ++t) {
    threads.emplace_back([&, t] {
      OsmesaRenderer r(scene);
      RayCastRenderer f(scene);
      for (int rep = 0; rep < 3; ++rep) {
        for (size_t i = 0; i < poses.size(); ++i) {
          r.Render(poses[i], out[t][i]);
          f.Render(poses[i], fast_out[t][i]);
        }
      }
    });
  }
  for (auto& th : threads) th.join();
  RayCastRenderer f(scene);
  for (size_t i = 0; i < poses.size(); ++i) {
    DepthImage one;
    f.Render(poses[i], one);
    for (int t = 0; t < 3; ++t) {
      EXPECT_EQ(out[t][i].depth, single[i].depth) << "thread " << t << " pose " << i;
      EXPECT_EQ(fast_out[t][i].depth, one.depth) << "thread " << t << " pose " << i;
    }
  }
}

TEST(Encodings, SixteenBitPngHoldsMillimetres) {
  testing::TempDir tmp;
  DepthImage img;
  img.Resize(4, 2);
  const float values[] = {0.0f, 0.0004f, 0.0006f, 1.2345f, 3.5f, 2.0f, 0.5f, 65.6f};
  for (int i = 0; i < 8; ++i) img.depth[i] = values[i];
  const std::string path = (tmp.path() / "d.png").string();
  WriteDepthPng16(path, img);
  const Grid<uint16_t> mm = ReadPngGray16(path);
  ASSERT_EQ(mm.rows, 2);
  ASSERT_EQ(mm.cols, 4);
  const uint16_t expected[] = {0, 0, 1, 1235, 3500, 2000, 500, 65535};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(mm.data[i], expected[i]) << i;
  const RgbImage preview = DepthPreview(img, 3.5);
  EXPECT_EQ(preview.rows, 2);
  EXPECT_NE(preview.at(0, 0), preview.at(0, 3));  // near and far differ
}

// The client's preview (from the protocol's millimetres) is the renderers' preview: the same ramp,
// The preview's table of colours (one per millimetre value, kept per thread and clip) gives each
// value DepthColour's own colour, for every value and after the clip changes.
TEST(Encodings, ColourPreviewTableIsDepthColourForEveryMillimetre) {
  Grid<uint16_t> mm(1, 65536);
  for (int i = 0; i < 65536; ++i) mm.data[i] = static_cast<uint16_t>(i);
  for (double clip : {3.5, 10.0, 3.5, 0.0015}) {
    const RgbImage preview = DepthPreviewOfMillimetres(mm, clip);
    int differing = 0;
    for (int i = 0; i < 65536; ++i) differing += preview.data[i] != DepthColour(i / 1000.0, clip);
    EXPECT_EQ(differing, 0) << "clip " << clip;
  }
}

// red when near, dark blue at the clip and beyond, for every depth a millimetre image can carry.
TEST(Encodings, ColourPreviewOfMillimetresIsTheRenderersPreview) {
  const double clip = 10.0;
  EXPECT_EQ(DepthColour(0.0, clip), (Rgb{220, 40, 30}));
  EXPECT_EQ(DepthColour(clip, clip), (Rgb{15, 15, 60}));
  EXPECT_EQ(DepthColour(65.535, clip), (Rgb{15, 15, 60}));
  DepthImage img;
  img.Resize(1001, 11);
  Grid<uint16_t> mm(11, 1001);
  for (size_t i = 0; i < img.depth.size(); ++i) {
    mm.data[i] = static_cast<uint16_t>(i * 10);  // 0 to 110.1 m in steps of 1 cm
    img.depth[i] = static_cast<float>(mm.data[i] / 1000.0);
  }
  const RgbImage from_mm = DepthPreviewOfMillimetres(mm, clip);
  const RgbImage from_depth = DepthPreview(img, clip);
  ASSERT_EQ(from_mm.rows, 11);
  ASSERT_EQ(from_mm.cols, 1001);
  int differing = 0;
  for (size_t i = 0; i < mm.data.size(); ++i) {
    for (int c = 0; c < 3; ++c)
      differing += std::abs(from_mm.data[i][c] - from_depth.data[i][c]) > 1;
  }
  EXPECT_EQ(differing, 0);
  // Along the ramp the colour changes: the picture is not near-black.
  std::set<Rgb> colours(from_mm.data.begin(), from_mm.data.begin() + 1000);
  EXPECT_GT(colours.size(), 300u);
}

TEST(BadInput, ResolutionsAndPosesAreRefused) {
  const auto scene = CompiledScene::Compile(LoadArea(testing::DemoYaml()));
  for (auto [w, h] :
       {std::pair{0, 240}, std::pair{320, 0}, std::pair{5000, 240}, std::pair{320, 4097}}) {
    CameraSpec k;
    k.width = w;
    k.height = h;
    try {
      RayCastRenderer r(scene, k);
      ADD_FAILURE() << w << "x" << h;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(w < 1 || w > 4096 ? "width" : "height"),
                std::string::npos)
          << e.what();
    }
    EXPECT_THROW(OsmesaRenderer(scene, k), std::invalid_argument);
  }
  RayCastRenderer r(scene);
  DepthImage img;
  auto expect = [&](const Pose2& p, const std::string& part) {
    try {
      r.Render(p, img);
      ADD_FAILURE() << p.x << "," << p.y;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expect({NAN, 3, 0}, "finite");
  expect({-5, 3, 0}, "outside the map");
  expect({0.92, 7.0, 0}, "inside wall");        // camera in the west wall
  expect({12.42, 2.8, 0}, "inside furniture");  // camera on the conference table
}

}  // namespace
}  // namespace gnbench
