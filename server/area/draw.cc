#include "server/area/draw.h"

#include <algorithm>
#include <cmath>

namespace gnbench {

Rgb BehaviorColor(Behavior b) {
  switch (b) {
    case Behavior::kCorridorFollow:
      return {30, 160, 60};
    case Behavior::kFindDoor:
      return {240, 140, 0};
    case Behavior::kTurnLeft:
      return {220, 30, 30};
    case Behavior::kTurnRight:
      return {30, 80, 230};
    case Behavior::kStraight:
      return {190, 40, 190};
  }
  return {0, 0, 0};
}

namespace {

void Put(RgbImage& image, int x, int y, Rgb color) {
  if (image.contains(y, x)) image.at(y, x) = color;
}

Rgb Blend(Rgb a, Rgb b, double t) {
  Rgb out;
  for (int i = 0; i < 3; ++i) out[i] = static_cast<uint8_t>(std::lround(a[i] * (1 - t) + b[i] * t));
  return out;
}

Rgb RoomTint(const Room& room) {
  // A stable hue per room id (golden-ratio steps), light enough to read the graph over.
  const double h = std::fmod(room.id * 0.618033988749895, 1.0) * 6.0;
  const int i = static_cast<int>(h);
  const double f = h - i;
  const double v = 1.0, s = 0.35, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = 0, g = 0, b = 0;
  switch (i % 6) {
    case 0:
      r = v;
      g = t;
      b = p;
      break;
    case 1:
      r = q;
      g = v;
      b = p;
      break;
    case 2:
      r = p;
      g = v;
      b = t;
      break;
    case 3:
      r = p;
      g = q;
      b = v;
      break;
    case 4:
      r = t;
      g = p;
      b = v;
      break;
    default:
      r = v;
      g = p;
      b = q;
      break;
  }
  return {static_cast<uint8_t>(r * 255), static_cast<uint8_t>(g * 255),
          static_cast<uint8_t>(b * 255)};
}

}  // namespace

void DrawLine(RgbImage& image, double x0, double y0, double x1, double y1, Rgb color, int width) {
  const double len = std::hypot(x1 - x0, y1 - y0);
  const int steps = std::max(1, static_cast<int>(std::ceil(len * 2)));
  const int half = width / 2;
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    const int x = static_cast<int>(std::lround(x0 + (x1 - x0) * t));
    const int y = static_cast<int>(std::lround(y0 + (y1 - y0) * t));
    for (int dy = -half; dy <= width - 1 - half; ++dy) {
      for (int dx = -half; dx <= width - 1 - half; ++dx) Put(image, x + dx, y + dy, color);
    }
  }
}

void DrawDisc(RgbImage& image, double x, double y, double radius, Rgb color) {
  const int r = static_cast<int>(std::ceil(radius));
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      if (dx * dx + dy * dy <= radius * radius) {
        Put(image, static_cast<int>(std::lround(x)) + dx, static_cast<int>(std::lround(y)) + dy,
            color);
      }
    }
  }
}

void DrawArrow(RgbImage& image, double x0, double y0, double x1, double y1, Rgb color, int width,
               double head) {
  DrawLine(image, x0, y0, x1, y1, color, width);
  const double a = std::atan2(y1 - y0, x1 - x0);
  for (double side : {-0.45, 0.45}) {
    DrawLine(image, x1, y1, x1 - head * std::cos(a + side), y1 - head * std::sin(a + side), color,
             width);
  }
}

RgbImage DrawArea(const Area& area, const DrawOptions& options) {
  const int s = std::max(1, options.scale);
  RgbImage image(area.rows * s, area.cols * s, Rgb{255, 255, 255});
  for (int r = 0; r < area.rows; ++r) {
    for (int c = 0; c < area.cols; ++c) {
      Rgb color{255, 255, 255};
      const Cell cell = area.obstacles.at(r, c);
      if (cell == Cell::kOccupied) {
        color = area.walls.at(r, c) ? Rgb{0, 0, 0} : Rgb{150, 95, 40};  // wall : furniture
      } else if (cell == Cell::kUnknown) {
        color = {190, 190, 190};
      } else {
        if (const Room* room = area.RoomById(area.semantic.at(r, c))) color = RoomTint(*room);
        if (area.clutter.at(r, c))
          color = Blend(color, Rgb{150, 95, 40}, 0.35);  // overhead clutter
      }
      for (int dy = 0; dy < s; ++dy) {
        for (int dx = 0; dx < s; ++dx) image.at(r * s + dy, c * s + dx) = color;
      }
    }
  }
  if (!options.graph) return image;
  const TopoMap& topo = area.topo;
  auto px = [&](const Node& n) {
    return Eigen::Vector2d((n.pixel.x() + 0.5) * s, (n.pixel.y() + 0.5) * s);
  };
  const double head = 2.5 * s;
  for (const Edge& e : topo.edges) {
    Eigen::Vector2d a = px(topo.nodes[e.source]), b = px(topo.nodes[e.target]);
    const Eigen::Vector2d d = b - a;
    if (d.norm() > 3.0 * s) b -= d.normalized() * 1.5 * s;  // keep the head off the target disc
    DrawArrow(image, a.x(), a.y(), b.x(), b.y(), BehaviorColor(e.behavior), 1, head);
  }
  if (options.plan) {
    for (int e : options.plan->edges) {
      const Eigen::Vector2d a = px(topo.nodes[topo.edges[e].source]),
                            b = px(topo.nodes[topo.edges[e].target]);
      DrawLine(image, a.x(), a.y(), b.x(), b.y(), Rgb{255, 200, 0}, 3);
      DrawArrow(image, a.x(), a.y(), b.x(), b.y(), BehaviorColor(topo.edges[e].behavior), 1, head);
    }
  }
  for (const Node& n : topo.nodes) {
    const Rgb color = n.kind == NodeKind::kRoom   ? Rgb{20, 20, 120}
                      : n.kind == NodeKind::kDoor ? Rgb{130, 0, 130}
                                                  : Rgb{0, 90, 0};
    const Eigen::Vector2d p = px(n);
    DrawDisc(image, p.x(), p.y(), 1.2 * s, color);
  }
  return image;
}

Eigen::Vector2d WorldToImage(const Area& area, const Eigen::Vector2d& w, int scale) {
  const double col = (w.x() - area.meta.origin_x) / area.resolution();
  const double row = (area.rows - 1) - (w.y() - area.meta.origin_y) / area.resolution();
  return Eigen::Vector2d((col + 0.5) * scale, (row + 0.5) * scale);
}

}  // namespace gnbench
