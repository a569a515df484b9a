#include "server/sim/depth_image.h"

#include <algorithm>
#include <cmath>

#include "server/area/depth_colour.h"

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
  for (size_t i = 0; i < image.depth.size(); ++i) out.data[i] = DepthColour(image.depth[i], clip);
  return out;
}

}  // namespace gnbench
