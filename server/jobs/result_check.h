#pragma once
// Workers.Complete's check of a worker's record against the episode it leased: the leased job's
// area, task and index, a known outcome, and numbers in range (plan completion finite in [0, 1],
// steps within the episode's step limit, finite non-negative lengths and times). A record that
// fails is not stored.
#include <string>

#include "proto/gnbench.pb.h"
#include "server/area/area.h"
#include "server/eval/episode.h"
#include "server/eval/task.h"

namespace gnbench {

// "" when `r` can be the record of episode `index` (task `task` on `area` under `options`), else
// what is wrong, naming the field: "result.area: 'area_1', not the leased episode's 'demo'".
std::string CheckLeasedResult(const proto::EpisodeResult& r, int index, const Area& area,
                              const NavTask& task, const EpisodeOptions& options);

}  // namespace gnbench
