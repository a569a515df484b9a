#include "server/area/depth_colour.h"

#include <algorithm>
#include <cmath>
#include <vector>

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
  // Each millimetre value's colour once (the same DepthColour, so the same bytes): a film renders
  // a preview a frame. Past the table every value is at or beyond the clip.
  thread_local double table_clip = -1;
  thread_local std::vector<Rgb> table;
  if (table_clip != clip) {
    table.clear();
    const double last = std::min(65535.0, std::ceil(std::max(0.0, clip) * 1000.0) + 1.0);
    for (int mm = 0; mm <= static_cast<int>(last); ++mm)
      table.push_back(DepthColour(mm / 1000.0, clip));
    table_clip = clip;
  }
  RgbImage out(millimetres.rows, millimetres.cols);
  for (size_t i = 0; i < millimetres.data.size(); ++i) {
    const uint16_t mm = millimetres.data[i];
    out.data[i] = mm < table.size() ? table[mm] : DepthColour(mm / 1000.0, clip);
  }
  return out;
}

}  // namespace gnbench
