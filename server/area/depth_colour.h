#pragma once
// The colour ramp of depth previews, shared by the server's renderers (server/sim/depth_image.h)
// and the thin client (gnbench render --preview), which has only millimetres.
#include <cstdint>

#include "server/area/image_io.h"

namespace gnbench {

// Near is warm, far is cool: red, yellow, green, cyan, blue from 0 to `clip` metres, and dark
// blue at `clip` and beyond (no return).
Rgb DepthColour(double metres, double clip);
// The 8-bit colour preview of a depth image in millimetres (uint16, as the protocol carries it).
RgbImage DepthPreviewOfMillimetres(const Grid<uint16_t>& millimetres, double clip);

}  // namespace gnbench
