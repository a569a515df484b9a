// The two stuck rules on hand-made pose sequences: a true stop, dithering, backing and filling,
// spinning in place either way, and slow progress.
#include "server/eval/stuck.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "server/area/tasks.h"

namespace gnbench {
namespace {

constexpr double kTurn = 20.0 * M_PI / 180.0;

// The index of the pose at which each rule first says stuck (-1: never), over poses p0, p1, ...
struct Verdicts {
  int authors = -1, gnbench = -1;
};
Verdicts Judge(const std::vector<Pose2>& poses) {
  AuthorsStuck authors(50, 0.5, kTurn);
  SummedStuck gnbench(50, 0.5, kTurn);
  Verdicts v;
  for (size_t k = 0; k < poses.size(); ++k) {
    if (authors.Add(poses[k]) && v.authors < 0) v.authors = static_cast<int>(k);
    if (k > 0) {
      const Pose2 &a = poses[k - 1], &b = poses[k];
      const double driven = std::hypot(b.x - a.x, b.y - a.y);
      const double turned = std::abs(WrapAngle(b.yaw - a.yaw));
      if (gnbench.Add(driven, turned) && v.gnbench < 0) v.gnbench = static_cast<int>(k);
    }
  }
  return v;
}

std::vector<Pose2> Poses(int n, const std::function<Pose2(int)>& at) {
  std::vector<Pose2> p;
  for (int k = 0; k < n; ++k) p.push_back(at(k));
  return p;
}

TEST(Stuck, ATrueStopIsStuckUnderBothRules) {
  const Verdicts v = Judge(Poses(200, [](int) { return Pose2{3, 4, 0.5}; }));
  EXPECT_EQ(v.authors, 49);  // 50 poses: the start and 49 steps
  EXPECT_EQ(v.gnbench, 50);  // 50 steps
}

TEST(Stuck, DitheringIsStuckOnlyUnderTheAuthorsRule) {
  // 0.3 m forward, 0.3 m back, every step: 15 m driven in 50 steps, no net motion.
  const Verdicts v = Judge(Poses(500, [](int k) { return Pose2{3 + 0.3 * (k % 2), 4, 0}; }));
  EXPECT_EQ(v.authors, 49);
  EXPECT_EQ(v.gnbench, -1);
}

TEST(Stuck, BackingAndFillingIsStuckOnlyUnderTheAuthorsRule) {
  // Three steps of 0.1 m forward turning 5 degrees left, three back turning right, repeated.
  const Verdicts v = Judge(Poses(500, [](int k) {
    const int phase = k % 6, out = phase <= 3 ? phase : 6 - phase;
    return Pose2{3 + 0.1 * out, 4, out * 5.0 * M_PI / 180.0};
  }));
  EXPECT_EQ(v.authors, 49);
  EXPECT_EQ(v.gnbench, -1);
}

TEST(Stuck, SpinningInPlaceIsStuckOnlyUnderTheAuthorsRule) {
  // 0.3 rad a step (1.5 rad/s at 5 Hz): 15 rad turned in 50 steps, the sim's yaw accumulating.
  const Verdicts right = Judge(Poses(500, [](int k) { return Pose2{3, 4, -0.3 * k}; }));
  // -14.7 rad faces -2.13: sin(-2.13 / 2) - sin(0) = -0.88, signed, so "no turn".
  EXPECT_EQ(right.authors, 49);
  EXPECT_EQ(right.gnbench, -1);
  const Verdicts left = Judge(Poses(500, [](int k) { return Pose2{3, 4, 0.3 * k}; }));
  // 14.7 rad faces 2.13: +0.88 is over 20 degrees' 0.35 at first; at pose 53 the window runs
  // from facing 1.2 to facing -2.95 (past pi): sin(-2.95 / 2) - sin(1.2 / 2) = -1.56.
  EXPECT_EQ(left.authors, 53);
  EXPECT_EQ(left.gnbench, -1);
}

TEST(Stuck, ANetTurnIsNoTurnWhenItLowersTheQuaternionsZ) {
  // Standing still, then a quarter turn in place within the window: to the right the authors'
  // delta is sin(-pi / 4) - 0 < 20 degrees (stuck), to the left it is +0.71 (not stuck).
  auto turn = [](double sign) {
    // 54 poses: from pose 54 on the window starts on the turn, where it is no longer 90 degrees.
    return Poses(54, [sign](int k) { return Pose2{3, 4, sign * std::min(k, 10) * M_PI / 20}; });
  };
  EXPECT_EQ(Judge(turn(-1)).authors, 49);
  EXPECT_EQ(Judge(turn(+1)).authors, -1);
  EXPECT_EQ(Judge(turn(-1)).gnbench, -1);  // 90 degrees turned in the window
}

TEST(Stuck, SlowProgressIsNotStuck) {
  // 1.2 cm a step: 0.59 m net over the authors' 49 steps, 0.6 m driven over gnbench's 50.
  const Verdicts v = Judge(Poses(500, [](int k) { return Pose2{3 + 0.012 * k, 4, 0}; }));
  EXPECT_EQ(v.authors, -1);
  EXPECT_EQ(v.gnbench, -1);
  // 0.8 cm a step: 0.39 m net, 0.4 m driven: stuck under both.
  const Verdicts slow = Judge(Poses(500, [](int k) { return Pose2{3 + 0.008 * k, 4, 0}; }));
  EXPECT_EQ(slow.authors, 49);
  EXPECT_EQ(slow.gnbench, 50);
}

}  // namespace
}  // namespace gnbench
