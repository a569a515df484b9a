#include "server/sim/depth_image.h"

#include <algorithm>
#include <cmath>

namespace gnbench {

std::string DepthToMillimetreBytes(const DepthImage& image) {
  const Grid<uint16_t> mm = DepthToMillimetres(image);
  std::string bytes(mm.data.size() * 2, '\0');
  for (size_t i = 0; i < mm.data.size(); ++i) {
    bytes[2 * i] = static_cast<char>(mm.data[i] & 0xff);
    bytes[2 * i + 1] = static_cast<char>(mm.data[i] >> 8);
  }
  return bytes;
}

Grid<uint16_t> DepthToMillimetres(const DepthImage& image) {
  Grid<uint16_t> mm(image.height, image.width);
  for (size_t i = 0; i < image.depth.size(); ++i) {
    const double v = std::clamp<double>(std::lround(image.depth[i] * 1000.0), 0.0, 65535.0);
    mm.data[i] = static_cast<uint16_t>(v);
  }
  return mm;
}

void WriteDepthPng16(const std::string& path, const DepthImage& image) {
  WritePngGray16(path, DepthToMillimetres(image));
}

RgbImage DepthPreview(const DepthImage& image, double clip) {
  RgbImage out(image.height, image.width);
  // A short piecewise-linear ramp: red, yellow, green, cyan, blue.
  static const double stops[5][3] = {
      {220, 40, 30}, {240, 220, 40}, {60, 200, 80}, {40, 190, 220}, {30, 40, 140}};
  for (size_t i = 0; i < image.depth.size(); ++i) {
    const double t = std::clamp(image.depth[i] / clip, 0.0, 1.0) * 4.0;
    const int k = std::min(3, static_cast<int>(t));
    const double f = t - k;
    Rgb c;
    for (int j = 0; j < 3; ++j)
      c[j] = static_cast<uint8_t>(stops[k][j] * (1 - f) + stops[k + 1][j] * f);
    if (image.depth[i] >= clip) c = {15, 15, 60};
    out.data[i] = c;
  }
  return out;
}

}  // namespace gnbench
