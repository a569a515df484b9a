#pragma once
// A finished job's stored episodes with what they ran on: the area, its scene and the task, for
// the replays, the gallery and the films (server/replay draws them). Who may see them is the
// caller's check (a public submission for the page; the owner, or open reads, for a film).
#include <memory>
#include <string>
#include <vector>

#include "server/jobs/area_registry.h"
#include "server/jobs/job_engine.h"
#include "server/jobs/job_spec.h"

namespace gnbench {

struct StoredEpisode {
  const Area* area = nullptr;
  NavTask task;
  proto::EpisodeResult episode;  // with its trace
};

// The episodes of ended job `info` (episode `index`, or every one when index < 0), each with its
// area and task. NOT_FOUND naming the episode when it is out of range or not stored.
grpc::Status LoadStoredEpisodes(JobEngine& jobs, const AreaRegistry& areas,
                                const ServerLimits& limits, const proto::JobInfo& info, int index,
                                std::vector<StoredEpisode>* out);

}  // namespace gnbench
