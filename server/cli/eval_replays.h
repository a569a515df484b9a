#pragma once
// gnbench-eval's films (--video: videos/episode_N.mp4) and offline replays (--html: index.html),
// made from the run's records after its reports (server/replay draws them).
#include <memory>
#include <string>
#include <vector>

#include "server/area/area.h"
#include "server/eval/episode.h"
#include "server/sim/scene.h"

namespace gnbench {

struct ReplayOutputs {
  bool video = false;
  double video_speed = 1.0;
  bool html = false;
  int workers = 1;  // threads making films and previews, as the run's episodes
};

// Writes what `outputs` asks into `out_dir` and prints what it wrote, with the films' cost.
// Episodes that never ran (no trace) get no film and no replay.
void WriteReplays(const std::string& out_dir, const Area& area,
                  const std::shared_ptr<const CompiledScene>& scene,
                  const std::vector<NavTask>& tasks, const std::vector<EpisodeRecord>& records,
                  const ReplayOutputs& outputs);

}  // namespace gnbench
