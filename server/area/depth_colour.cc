#include "server/area/depth_colour.h"

#include <algorithm>

namespace gnbench {

Rgb DepthColour(double metres, double clip) {
  // A short piecewise-linear ramp: red, yellow, green, cyan, blue.
  static const double stops[5][3] = {
      {220, 40, 30}, {240, 220, 40}, {60, 200, 80}, {40, 190, 220}, {30, 40, 140}};
  if (metres >= clip) return {15, 15, 60};
  const double t = std::clamp(metres / clip, 0.0, 1.0) * 4.0;
  const int k = std::min(3, static_cast<int>(t));
  const double f = t - k;
  Rgb c;
  for (int j = 0; j < 3; ++j)
    c[j] = static_cast<uint8_t>(stops[k][j] * (1 - f) + stops[k + 1][j] * f);
  return c;
}

RgbImage DepthPreviewOfMillimetres(const Grid<uint16_t>& millimetres, double clip) {
  RgbImage out(millimetres.rows, millimetres.cols);
  for (size_t i = 0; i < millimetres.data.size(); ++i) {
    out.data[i] = DepthColour(millimetres.data[i] / 1000.0, clip);
  }
  return out;
}

}  // namespace gnbench
