#pragma once
// PNG reading and writing through libpng.
#include <array>
#include <cstdint>
#include <string>

#include "server/area/grid.h"

namespace gnbench {

using Rgb = std::array<uint8_t, 3>;
using RgbImage = Grid<Rgb>;

// Reads any PNG as 8-bit grey (colour is averaged, alpha dropped, 16-bit reduced, palettes
// expanded, as ROS map_server reads occupancy images). Throws BundleError naming the path.
Grid<uint8_t> ReadPngGray(const std::string& path);

// Reads a 16-bit grey PNG exactly (8-bit images are widened). Throws BundleError naming the path.
Grid<uint16_t> ReadPngGray16(const std::string& path);

void WritePngGray(const std::string& path, const Grid<uint8_t>& image);
void WritePngGray16(const std::string& path, const Grid<uint16_t>& image);
void WritePngRgb(const std::string& path, const RgbImage& image);
// The PNG file bytes of an image, in memory.
std::string EncodePngRgb(const RgbImage& image);

}  // namespace gnbench
