#include "server/gym/episode_picture.h"

#include <algorithm>
#include <cmath>

#include "server/sim/robot.h"

namespace gnbench::gym {

RgbImage DrawEpisode(const Area& area, const Plan* plan, const std::vector<Pose2>& path,
                     int scale) {
  const int s = std::max(1, scale);
  DrawOptions options;
  options.scale = s;
  options.plan = plan;
  RgbImage image = DrawArea(area, options);
  auto at = [&](const Pose2& p) { return WorldToImage(area, Eigen::Vector2d(p.x, p.y), s); };
  for (size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector2d a = at(path[i - 1]), b = at(path[i]);
    DrawLine(image, a.x(), a.y(), b.x(), b.y(), kPathColor, std::max(1, s));
  }
  if (!path.empty()) {
    const Pose2& p = path.back();
    const Eigen::Vector2d c = at(p);
    const double r = RobotSpec::kRadius / area.resolution() * s;  // on the picture
    DrawDisc(image, c.x(), c.y(), r, kRobotColor);
    // The heading: y grows upwards in the world and downwards in the picture.
    const double hx = c.x() + 2 * r * std::cos(p.yaw), hy = c.y() - 2 * r * std::sin(p.yaw);
    DrawLine(image, c.x(), c.y(), hx, hy, kRobotColor, std::max(1, s));
  }
  return image;
}

}  // namespace gnbench::gym
