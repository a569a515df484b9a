#pragma once
// Pictures of episodes, like the paper's Fig. 5: the area around the plan, the plan, the driven
// path coloured by time, the plan nodes reached, and where and why the episode failed.
#include <vector>

#include "server/area/draw.h"
#include "server/eval/episode.h"

namespace gnbench {

class EpisodePainter {
 public:
  explicit EpisodePainter(const Area& area, int scale = 2);
  // The picture of one episode (its record needs the trace). Failure markers: deviation red,
  // collision black, stuck orange, step limit purple, a cross at the last pose.
  RgbImage Paint(const NavTask& task, const EpisodeRecord& record) const;

 private:
  const Area& area_;
  int scale_;
  RgbImage base_;  // the whole area, drawn once
};

// Tiles pictures into a grid, each shrunk to fit a `cell` x `cell` square.
RgbImage PictureGrid(const std::vector<RgbImage>& pictures, int cell = 320);

}  // namespace gnbench
