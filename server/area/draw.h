#pragma once
// A picture of an area for people: walls, furniture, clutter, rooms tinted, nodes and edges.
#include "server/area/area.h"
#include "server/area/image_io.h"
#include "server/area/planner.h"

namespace gnbench {

struct DrawOptions {
  int scale = 2;               // output pixels per map cell
  const Plan* plan = nullptr;  // drawn over the graph when set
  bool graph = true;           // false: the map alone (no nodes, edges or plan)
};

// Colours of the edges by behaviour (also used by later plots).
Rgb BehaviorColor(Behavior b);

RgbImage DrawArea(const Area& area, const DrawOptions& options = {});

// Where a world point (metres) falls in DrawArea's picture at `scale` (x = col, y = row, pixel
// centres), for drawing over it.
Eigen::Vector2d WorldToImage(const Area& area, const Eigen::Vector2d& world, int scale);

// Primitives on an image, coordinates in image pixels (x = col, y = row).
void DrawLine(RgbImage& image, double x0, double y0, double x1, double y1, Rgb color,
              int width = 1);
void DrawDisc(RgbImage& image, double x, double y, double radius, Rgb color);
void DrawArrow(RgbImage& image, double x0, double y0, double x1, double y1, Rgb color, int width,
               double head);

}  // namespace gnbench
