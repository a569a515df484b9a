#include "server/jobs/job_episodes.h"

namespace gnbench {

grpc::Status LoadStoredEpisodes(JobEngine& jobs, const AreaRegistry& areas,
                                const ServerLimits& limits, const proto::JobInfo& info, int index,
                                std::vector<StoredEpisode>* out) {
  out->clear();
  if (index >= info.total()) {
    return {grpc::StatusCode::NOT_FOUND, "episode: " + std::to_string(index) + " is not in 0.." +
                                             std::to_string(info.total() - 1)};
  }
  ExpandedJob ex;
  if (grpc::Status s = ExpandJob(info.spec(), areas, limits, nullptr, &ex, true); !s.ok())
    return {grpc::StatusCode::FAILED_PRECONDITION, "job: " + info.id() + ": " + s.error_message()};
  std::vector<proto::EpisodeResult> stored;
  if (grpc::Status s = jobs.StoredEpisodes(info.id(), &stored); !s.ok()) return s;
  // Episode i is task i of the job's task order: the areas in turn, each area's tasks in order.
  std::vector<std::pair<const Area*, const NavTask*>> order;
  for (const AreaTasks& a : ex.areas)
    for (const NavTask& t : a.tasks) order.emplace_back(a.area, &t);
  for (proto::EpisodeResult& e : stored) {
    if ((index >= 0 && e.index() != index) || e.index() < 0 ||
        e.index() >= static_cast<int>(order.size()))
      continue;
    StoredEpisode se;
    se.area = order[e.index()].first;
    se.task = *order[e.index()].second;
    se.episode = std::move(e);
    out->push_back(std::move(se));
  }
  if (index >= 0 && out->empty())
    return {grpc::StatusCode::NOT_FOUND, "episode: " + std::to_string(index) + " is not stored"};
  return grpc::Status::OK;
}

}  // namespace gnbench
