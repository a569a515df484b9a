#pragma once
// A depth image: z-depth in metres, row 0 at the top, and its encodings for people and files.
#include <cstdint>
#include <string>
#include <vector>

#include "server/area/image_io.h"

namespace gnbench {

struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<float> depth;  // row-major, metres along the optical axis
  float at(int u, int v) const { return depth[static_cast<size_t>(v) * width + u]; }
  float& at(int u, int v) { return depth[static_cast<size_t>(v) * width + u]; }
  void Resize(int w, int h) {
    width = w;
    height = h;
    depth.assign(static_cast<size_t>(w) * h, 0.f);
  }
};

// Millimetres, rounded, as uint16 (what the remote-agent protocol and 16-bit PNGs carry).
Grid<uint16_t> DepthToMillimetres(const DepthImage& image);
// The same millimetres as bytes, uint16 little-endian, row-major (proto DepthImage.depth_mm).
std::string DepthToMillimetreBytes(const DepthImage& image);
void WriteDepthPng16(const std::string& path, const DepthImage& image);
// 8-bit colour preview: near is warm, far is cool, `clip` and beyond dark blue (DepthColour,
// server/area/depth_colour.h).
RgbImage DepthPreview(const DepthImage& image, double clip);

}  // namespace gnbench
