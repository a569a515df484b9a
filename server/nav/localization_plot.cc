#include "server/nav/localization_plot.h"

#include <algorithm>
#include <cmath>

namespace gnbench {

namespace {

// One panel's drawing over its crop `img` (origin c0, r0 in the whole picture): the subgraph's
// edges shaded by probability, the estimate, the true node and the robot.
void DrawPanel(RgbImage& img, const Area& area, const LocalizationStep& ls, const StepRecord& sr,
               int c0, int r0, int scale) {
  const TopoMap& t = area.topo;
  auto local = [&](const Eigen::Vector2d& w) -> Eigen::Vector2d {
    return WorldToImage(area, w, scale) - Eigen::Vector2d(c0, r0);
  };
  const float top = *std::max_element(ls.probability.begin(), ls.probability.end());
  std::vector<size_t> order(ls.edges.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return ls.probability[a] < ls.probability[b]; });
  for (size_t i : order) {  // the most probable drawn last, on top
    const Edge& e = t.edges[static_cast<size_t>(ls.edges[i])];
    const double f = top > 0 ? ls.probability[i] / top : 0.0;
    const Rgb col{static_cast<uint8_t>(200 - 10 * f), static_cast<uint8_t>(200 * (1 - f)),
                  static_cast<uint8_t>(200 * (1 - f))};
    const Eigen::Vector2d a = local(t.nodes[e.source].world), b = local(t.nodes[e.target].world);
    DrawArrow(img, a.x(), a.y(), b.x(), b.y(), col, 1 + static_cast<int>(std::lround(4 * f)),
              3.0 * scale);
  }
  if (ls.estimate >= 0) {
    const Eigen::Vector2d p = local(t.nodes[static_cast<size_t>(ls.estimate)].world);
    DrawDisc(img, p.x(), p.y(), 5.0 * scale, Rgb{0, 170, 0});
    DrawDisc(img, p.x(), p.y(), 3.4 * scale, Rgb{255, 255, 255});
  }
  if (sr.node >= 0) {
    const Eigen::Vector2d p = local(t.nodes[static_cast<size_t>(sr.node)].world);
    DrawDisc(img, p.x(), p.y(), 2.0 * scale, Rgb{0, 0, 0});
  }
  const Eigen::Vector2d r = local({sr.pose.x, sr.pose.y});
  const double len = 0.35 / area.resolution() * scale;
  DrawLine(img, r.x(), r.y(), r.x() + len * std::cos(sr.pose.yaw),
           r.y() - len * std::sin(sr.pose.yaw), Rgb{0, 0, 200}, 2);
  DrawDisc(img, r.x(), r.y(), 0.17 / area.resolution() * scale, Rgb{0, 0, 200});
}

}  // namespace

RgbImage PaintLocalization(const Area& area, const EpisodeRecord& record,
                           const std::vector<LocalizationStep>& trace, int panels, double half_m,
                           int scale) {
  DrawOptions o;
  o.scale = scale;
  o.graph = false;
  const RgbImage base = DrawArea(area, o);
  auto to_px = [&](const Eigen::Vector2d& w) -> Eigen::Vector2d {
    return WorldToImage(area, w, scale);
  };
  std::vector<size_t> picks;  // steps that had a subgraph
  for (size_t i = 0; i < trace.size(); ++i) {
    if (!trace[i].edges.empty() && trace[i].step < static_cast<int>(record.trace.size()))
      picks.push_back(i);
  }
  std::vector<RgbImage> tiles;
  const int n = std::min<int>(panels, static_cast<int>(picks.size()));
  const int side = static_cast<int>(2 * half_m / area.resolution() * scale);
  for (int k = 0; k < n; ++k) {
    const LocalizationStep& ls =
        trace[picks[n == 1 ? 0 : static_cast<size_t>(k) * (picks.size() - 1) / (n - 1)]];
    const StepRecord& sr = record.trace[static_cast<size_t>(ls.step)];
    const Eigen::Vector2d c = to_px({sr.pose.x, sr.pose.y});
    const int c0 = static_cast<int>(c.x()) - side / 2, r0 = static_cast<int>(c.y()) - side / 2;
    RgbImage img(side, side);
    for (int r = 0; r < side; ++r) {
      for (int q = 0; q < side; ++q) {
        const int rr = r0 + r, cc = c0 + q;
        img.at(r, q) = (rr >= 0 && rr < base.rows && cc >= 0 && cc < base.cols)
                           ? base.at(rr, cc)
                           : Rgb{255, 255, 255};
      }
    }
    DrawPanel(img, area, ls, sr, c0, r0, scale);
    tiles.push_back(std::move(img));
  }
  if (tiles.empty()) return RgbImage(1, 1);
  // One row of panels, oldest left.
  RgbImage out(side, n * side + (n - 1) * 4);
  for (int r = 0; r < out.rows; ++r) {
    for (int q = 0; q < out.cols; ++q) out.at(r, q) = Rgb{255, 255, 255};
  }
  for (int k = 0; k < n; ++k) {
    for (int r = 0; r < side; ++r) {
      for (int q = 0; q < side; ++q)
        out.at(r, k * (side + 4) + q) = tiles[static_cast<size_t>(k)].at(r, q);
    }
  }
  return out;
}

}  // namespace gnbench
