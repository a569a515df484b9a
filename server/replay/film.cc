#include "server/replay/film.h"

#include <stdexcept>

#include "server/replay/film_frames.h"
#include "server/replay/mp4_encoder.h"

namespace gnbench {

FilmInfo WriteFilm(const std::string& path, const proto::Replay& replay, const RgbImage& map,
                   const std::shared_ptr<const CompiledScene>& scene, const FilmOptions& options) {
  if (!(options.speed > 0) || options.speed > 1000)
    throw std::invalid_argument("--video-speed: " + std::to_string(options.speed) +
                                " is not a speed in (0, 1000]");
  const int steps = replay.episode().trace_size();
  if (steps == 0) {
    throw std::invalid_argument("episode " + std::to_string(replay.index()) +
                                ": no trace to film (it never ran)");
  }
  FilmInfo info;
  info.width = kFilmWidth;
  info.height = kFilmHeight;
  info.fps = 1.0 / replay.step_seconds() * options.speed;
  FilmFrames frames(replay, map, scene, info.width, info.height);
  Mp4Encoder encoder(path, info.width, info.height, info.fps);
  for (int k = 0; k < steps; ++k) encoder.Add(frames.Draw(k), frames.stride());
  encoder.Finish();
  info.frames = encoder.frames();
  return info;
}

}  // namespace gnbench
