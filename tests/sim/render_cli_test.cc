// gnbench-render, run as a person would run it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "server/area/image_io.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

std::string Tool() { return (testing::BinaryDir() / "gnbench-render").string(); }

TEST(RenderCli, WritesDepthAndPreview) {
  testing::TempDir tmp;
  const std::string depth = (tmp.path() / "d.png").string(),
                    preview = (tmp.path() / "p.png").string();
  for (const char* renderer : {"fast", "osmesa"}) {
    // In hallway_1 facing east: the corridor runs on beyond the clip distance.
    const auto r = testing::RunCommand(Tool() + " " + testing::DemoYaml() + " --pose 5,7,0 -o " +
                                       depth + " --preview " + preview + " --renderer " + renderer);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const Grid<uint16_t> mm = ReadPngGray16(depth);
    ASSERT_EQ(mm.rows, 240);
    ASSERT_EQ(mm.cols, 320);
    EXPECT_EQ(mm.at(100, 160), 3500) << renderer;  // straight ahead, above the floor: clipped
    // The bottom row sees the floor 0.45 m below the camera.
    EXPECT_NEAR(mm.at(239, 160), 1000.0 * 0.45 / ((119.5) / (160.0 / std::tan(75 * M_PI / 180))),
                2.0);
    EXPECT_EQ(ReadPngGray(preview).cols, 320);
  }
}

TEST(RenderCli, BadInputIsOneClearLine) {
  testing::TempDir tmp;
  const std::string out = (tmp.path() / "d.png").string();
  auto r = testing::RunCommand(Tool() + " " + testing::DemoYaml() + " --pose 1.0,7,0 -o " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("collision with wall"), std::string::npos) << r.output;
  r = testing::RunCommand(Tool() + " " + testing::DemoYaml() + " --pose 5,7 -o " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--pose"), std::string::npos) << r.output;
  r = testing::RunCommand(Tool() + " " + testing::DemoYaml() + " --pose 5,7,0 --width 0 -o " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("width"), std::string::npos) << r.output;
  r = testing::RunCommand(Tool() + " " + testing::DemoYaml() + " --pose 500,7,0 -o " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("outside the map"), std::string::npos) << r.output;
  r = testing::RunCommand(Tool() + " " + testing::DemoYaml() + " --pose nan,7,0 -o " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace gnbench
