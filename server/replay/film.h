#pragma once
// Films of episodes (gnbench-eval --video, gnbench replay): one frame per step with the replay's
// panels, the map with the plan, the path so far and the robot; the depth the robot saw; the plan
// with the edge being run, the behaviours (the plan's against the agent's), the step, sim time,
// command and, at the end, the ending and its reason. Drawn with cairo, encoded by Mp4Encoder.
#include <memory>
#include <string>

#include "proto/gnbench.pb.h"
#include "server/area/image_io.h"
#include "server/sim/scene.h"

namespace gnbench {

struct FilmOptions {
  double speed = 1.0;  // 1: real time (one frame per 0.2 s step, 5 fps); S: S times faster
};

struct FilmInfo {
  int frames = 0;
  int width = 0;
  int height = 0;
  double fps = 0;
};

// The frame size of every film.
inline constexpr int kFilmWidth = 800;
inline constexpr int kFilmHeight = 450;

// Writes the film of `replay` (its episode with the trace) over `map` (ReplayMap), with depth
// rendered from `scene` at each step's pose. Throws std::invalid_argument for an episode without
// a trace or a speed that is not positive, std::runtime_error when the file cannot be written.
FilmInfo WriteFilm(const std::string& path, const proto::Replay& replay, const RgbImage& map,
                   const std::shared_ptr<const CompiledScene>& scene,
                   const FilmOptions& options = {});

}  // namespace gnbench
