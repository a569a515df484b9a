// MuJoCo scenes of the areas and the robot stepping in them: geometry, exact collisions, bad input.
#include "server/sim/sim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "server/area/bundle.h"
#include "server/area/tasks.h"
#include "server/sim/robot.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

// Independent truth: distance from a point to the nearest obstacle cell (any png cell that is
// not free), as a rectangle, or to the map's edge. Written without the scene's boxes.
double DistanceToObstacles(const Area& a, double x, double y, double window = 1.0) {
  const double res = a.resolution();
  const Pixel p = a.WorldToPixel({x, y});
  const int n = static_cast<int>(std::ceil(window / res)) + 1;
  double best = 1e9;
  for (int r = p.row - n; r <= p.row + n; ++r) {
    for (int c = p.col - n; c <= p.col + n; ++c) {
      if (a.InImage({r, c}) && a.obstacles.at(r, c) == Cell::kFree) continue;
      if (!a.InImage({r, c}))
        continue;  // beyond the map: not geometry (the map edge is unknown cells)
      const Eigen::Vector2d cc = a.PixelToWorld(r, c);
      const double dx = std::max(0.0, std::abs(x - cc.x()) - res / 2);
      const double dy = std::max(0.0, std::abs(y - cc.y()) - res / 2);
      best = std::min(best, std::hypot(dx, dy));
    }
  }
  return best;
}

void CheckSceneCoversObstacles(const Area& area) {
  const auto scene = CompiledScene::Compile(area);
  const SceneGeometry& g = scene->geometry();
  Grid<int> cover(area.rows, area.cols, 0);
  for (const ObstacleBox& b : g.boxes) {
    for (int r = b.row0; r < b.row0 + b.rows; ++r) {
      for (int c = b.col0; c < b.col0 + b.cols; ++c) {
        ++cover.at(r, c);
        const bool wall = area.obstacles.at(r, c) == Cell::kUnknown || area.walls.at(r, c);
        ASSERT_EQ(b.kind, wall ? Obstacle::kWall : Obstacle::kFurniture);
      }
    }
    EXPECT_DOUBLE_EQ(b.height, b.kind == Obstacle::kWall ? 3.0 : 0.8);
  }
  int cells = 0;
  for (int r = 0; r < area.rows; ++r) {
    for (int c = 0; c < area.cols; ++c) {
      const bool obstacle = area.obstacles.at(r, c) != Cell::kFree;
      cells += obstacle;
      ASSERT_EQ(cover.at(r, c), obstacle ? 1 : 0) << area.name << " cell " << r << "," << c;
    }
  }
  // Few geoms: rectangles merge many cells each.
  EXPECT_LT(g.boxes.size() * 4, static_cast<size_t>(cells)) << area.name;
  EXPECT_EQ(scene->model()->ngeom, static_cast<int>(g.boxes.size()) + 3);  // floor, ceiling, robot
  std::printf("%s: %d obstacle cells in %zu boxes\n", area.name.c_str(), cells, g.boxes.size());
}

TEST(Scene, DemoCompilesAndCoversExactlyTheObstacleCells) {
  CheckSceneCoversObstacles(LoadArea(testing::DemoYaml()));
}

TEST(Scene, SharedAreasCompileAndCoverExactlyTheObstacleCells) {
  GNBENCH_REQUIRE_SHARED_MAPS();
  for (const auto& a : testing::kSharedAreas)
    CheckSceneCoversObstacles(LoadArea(testing::SharedYaml(a)));
}

TEST(Scene, OverheadClutterIsNotAnObstacle) {
  const Area area = LoadArea(testing::DemoYaml());
  const auto scene = CompiledScene::Compile(area);
  int overhead = 0;
  for (int r = 0; r < area.rows; ++r) {
    for (int c = 0; c < area.cols; ++c) {
      if (area.clutter.at(r, c) && area.obstacles.at(r, c) == Cell::kFree) {
        ++overhead;
        EXPECT_EQ(scene->geometry().kind.at(r, c), 0);
      }
    }
  }
  EXPECT_GT(overhead, 0);
}

class DemoSim : public ::testing::Test {
 protected:
  void SetUp() override {
    area_ = LoadArea(testing::DemoYaml());
    scene_ = CompiledScene::Compile(area_);
  }
  // Drives straight at `v` until a collision or `steps` periods.
  StepResult Drive(Sim& sim, double v, double w, int steps) {
    StepResult r;
    for (int i = 0; i < steps; ++i) {
      r = sim.Step(v, w);
      if (r.collided) break;
    }
    return r;
  }
  Area area_;
  std::shared_ptr<const CompiledScene> scene_;
};

TEST_F(DemoSim, DrivingIntoAWallCollidesWhereTheDiscTouches) {
  Sim sim(scene_);
  sim.Reset({3.5, 3.8, M_PI});  // office_1, facing its west wall (cells centred 0.95..1.05 m)
  const StepResult r = Drive(sim, 0.5, 0, 60);
  ASSERT_TRUE(r.collided);
  EXPECT_EQ(r.hit, Obstacle::kWall);
  const double touch = 1.075 + RobotSpec::kRadius;  // wall face + radius; moving west
  EXPECT_LE(r.pose.x, touch);
  EXPECT_GT(r.pose.x, touch - 0.011);  // within one 0.02 s substep at 0.5 m/s
}

TEST_F(DemoSim, DrivingIntoFurnitureCollidesAsFurniture) {
  Sim sim(scene_);
  sim.Reset({8.5, 2.75, 0});  // office_2, facing the box at x 9.5..10.0
  const StepResult r = Drive(sim, 0.5, 0, 60);
  ASSERT_TRUE(r.collided);
  EXPECT_EQ(r.hit, Obstacle::kFurniture);
  const double touch = 9.475 - RobotSpec::kRadius;  // moving east: contact once x >= touch
  EXPECT_GE(r.pose.x, touch);
  EXPECT_LT(r.pose.x, touch + 0.011);
}

TEST_F(DemoSim, DrivingAlongTheCorridorUnderTheSignDoesNotCollide) {
  Sim sim(scene_);
  sim.Reset({2.0, 7.0, 0});
  const StepResult r = Drive(sim, 0.5, 0, 190);  // 19 m east, under the overhead sign at x = 10
  EXPECT_FALSE(r.collided) << "at " << r.pose.x << ", " << r.pose.y;
  EXPECT_NEAR(r.pose.x, 21.0, 1e-6);
  EXPECT_NEAR(r.pose.y, 7.0, 1e-9);
  EXPECT_NEAR(r.time, 38.0, 1e-6);
}

TEST_F(DemoSim, SpeedsAreCappedAndStepsLastOnePeriod) {
  Sim sim(scene_);
  sim.Reset({14.0, 7.0, 0});
  StepResult r = sim.Step(3.0, 0);
  EXPECT_NEAR(r.pose.x - 14.0, RobotSpec::kMaxLinear * 0.2, 1e-9);
  EXPECT_NEAR(r.time, 0.2, 1e-12);
  r = sim.Step(0, -9.0);
  EXPECT_NEAR(r.pose.yaw, -RobotSpec::kMaxAngular * 0.2, 1e-9);
  r = sim.Step(-1.0, 0);  // reverse is allowed, capped likewise
  EXPECT_NEAR(std::hypot(r.pose.x - (14.0 + 0.1), r.pose.y - 7.0), 0.1, 1e-9);
}

TEST_F(DemoSim, BadPosesAndCommandsAreRefused) {
  Sim sim(scene_);
  auto expect = [&](const Pose2& p, const std::string& part) {
    try {
      sim.Reset(p);
      ADD_FAILURE() << "accepted " << p.x << "," << p.y;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expect({NAN, 1, 0}, "finite");
  expect({1, 1, INFINITY}, "finite");
  expect({-30, 7, 0}, "outside the map");
  expect({1.0, 7.0, 0}, "collision with wall");        // in the west wall
  expect({14.0, 2.8, 0}, "collision with furniture");  // on the conference table
  expect({12.5, 6.2, 0}, "collision with wall");       // overlapping a wall by its radius
  sim.Reset({14.0, 7.0, 0});
  EXPECT_THROW(sim.Step(NAN, 0), std::invalid_argument);
  EXPECT_THROW(sim.Step(0, INFINITY), std::invalid_argument);
}

// Exactness against the independent disc-versus-cells distance: Reset refuses exactly the poses
// whose disc overlaps an obstacle cell, and a straight drive stops where the disc first touches.
void CheckCollisionTruth(const Area& area, unsigned seed) {
  const auto scene = CompiledScene::Compile(area);
  Sim sim(scene);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> row(0, area.rows - 1), col(0, area.cols - 1);
  std::uniform_real_distribution<double> unit(-0.5, 0.5), yaw(-M_PI, M_PI);
  int tested = 0, refused = 0;
  while (tested < 1500) {
    const int r = row(rng), c = col(rng);
    if (area.obstacles.at(r, c) != Cell::kFree || area.clearance.at(r, c) > 0.4) continue;
    const Eigen::Vector2d w = area.PixelToWorld(r + unit(rng), c + unit(rng));
    const double d = DistanceToObstacles(area, w.x(), w.y());
    if (std::abs(d - RobotSpec::kRadius) < 1e-3) continue;  // too close to call
    ++tested;
    bool accepted = true;
    try {
      sim.Reset({w.x(), w.y(), yaw(rng)});
    } catch (const std::invalid_argument&) {
      accepted = false;
    }
    refused += !accepted;
    ASSERT_EQ(accepted, d > RobotSpec::kRadius)
        << area.name << " at " << w.x() << "," << w.y() << " d=" << d;
  }
  EXPECT_GT(refused, 100);
  EXPECT_LT(refused, 1400);
  // Straight drives from free poses: the first contact matches the swept-disc truth.
  int drives = 0;
  while (drives < 150) {
    const int r = row(rng), c = col(rng);
    if (area.clearance.at(r, c) < 0.3) continue;
    const Eigen::Vector2d w = area.PixelToWorld(r, c);
    const double a = yaw(rng);
    sim.Reset({w.x(), w.y(), a});
    ++drives;
    double truth = -1;  // distance along the line where the disc first overlaps a cell
    for (double s = 0; s < 6.0; s += 0.0005) {
      if (DistanceToObstacles(area, w.x() + s * std::cos(a), w.y() + s * std::sin(a), 0.5) <
          RobotSpec::kRadius) {
        truth = s;
        break;
      }
    }
    StepResult res;
    for (int i = 0; i < 60 && !res.collided; ++i) res = sim.Step(0.5, 0);
    const double travelled = std::hypot(res.pose.x - w.x(), res.pose.y - w.y());
    if (truth < 0) {
      EXPECT_FALSE(res.collided && !res.left_map) << area.name;
      continue;
    }
    ASSERT_TRUE(res.collided) << area.name << " from " << w.x() << "," << w.y() << " heading " << a;
    EXPECT_GE(travelled, truth - 0.0005) << area.name;  // not before the disc touches
    EXPECT_LE(travelled, truth + 0.0105) << area.name;  // and within one substep after
  }
}

TEST_F(DemoSim, CollisionsAreExact) { CheckCollisionTruth(area_, 11); }

TEST(SharedSim, CollisionsAreExactOnArea3) {
  GNBENCH_REQUIRE_SHARED_MAPS();
  CheckCollisionTruth(LoadArea(testing::SharedYaml("area_3")), 12);
}

TEST(SharedSim, AuthorsTaskStartsAreFree) {
  GNBENCH_REQUIRE_SHARED_MAPS();
  for (const auto& name : testing::kSharedAreas) {
    const Area area = LoadArea(testing::SharedYaml(name));
    Sim sim(CompiledScene::Compile(area));
    for (const AuthorTask& t : LoadAuthorTasks(testing::SharedTasks(name))) {
      const ConvertedTask c = ConvertAuthorTask(area, t);
      EXPECT_NO_THROW(sim.Reset(c.start_pose)) << name << " task " << t.index;
    }
  }
}

TEST_F(DemoSim, SameCommandsGiveSamePoses) {
  Sim a(scene_), b(scene_);
  a.Reset({3.5, 3.8, 1.2});
  b.Reset({3.5, 3.8, 1.2});
  for (int i = 0; i < 30; ++i) {
    const double v = 0.3 + 0.1 * std::sin(i), w = 0.8 * std::cos(0.3 * i);
    const StepResult ra = a.Step(v, w), rb = b.Step(v, w);
    ASSERT_EQ(ra.pose.x, rb.pose.x);
    ASSERT_EQ(ra.pose.y, rb.pose.y);
    ASSERT_EQ(ra.pose.yaw, rb.pose.yaw);
    ASSERT_EQ(ra.collided, rb.collided);
    if (ra.collided) break;
  }
}

// The robot's kinematics are defined once (server/sim/robot.h): in free space Sim::Step moves the
// robot exactly as IntegrateFreeSpace integrates the clamped command, which the expert's dry run
// uses.
TEST(Robot, SimStepIntegratesTheRobotsKinematics) {
  const Area area = LoadArea(testing::DemoYaml());
  Sim sim(CompiledScene::Compile(area));
  for (const Command c :
       {Command{0.5, 0.0}, Command{0.3, 1.2}, Command{-0.2, -0.7}, Command{2.0, 5.0}}) {
    const Pose2 start{6.0, 7.0, 0.3};
    sim.Reset(start);
    Pose2 expected = start;
    for (int period = 0; period < 5; ++period) {
      const StepResult r = sim.Step(c.v, c.w);
      ASSERT_FALSE(r.collided);
      expected = IntegrateFreeSpace(expected, c.v, c.w);
      EXPECT_NEAR(r.pose.x, expected.x, 1e-9) << c.v << " " << c.w;
      EXPECT_NEAR(r.pose.y, expected.y, 1e-9) << c.v << " " << c.w;
      EXPECT_NEAR(WrapAngle(r.pose.yaw - expected.yaw), 0.0, 1e-9) << c.v << " " << c.w;
    }
  }
  // The caps: a command beyond them moves the robot as the capped command does.
  EXPECT_EQ(ClampLinear(2.0), RobotSpec::kMaxLinear);
  EXPECT_EQ(ClampAngular(-5.0), -RobotSpec::kMaxAngular);
  const Pose2 a = IntegrateFreeSpace({0, 0, 0}, 2.0, 5.0),
              b = IntegrateFreeSpace({0, 0, 0}, 0.5, 1.5);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.yaw, b.yaw);
  EXPECT_NEAR(b.yaw, 1.5 * RobotSpec::kControlPeriod, 1e-12);
}

}  // namespace
}  // namespace gnbench
