#pragma once
// A job as the job engine holds it while it is queued or running, or as read back from the store:
// its info, its expanded episodes, their results and who is running which.
#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "proto/gnbench.pb.h"
#include "server/jobs/job_spec.h"

namespace gnbench {

// Queued or running.
inline bool JobActive(proto::JobState s) {
  return s == proto::JOB_QUEUED || s == proto::JOB_RUNNING;
}

struct Job {
  proto::JobInfo info;
  ExpandedJob expanded;
  std::vector<std::optional<proto::EpisodeResult>>
      results;              // by index; freed once the report is built
  std::deque<int> pending;  // indices no worker has started (server jobs)
  int in_flight = 0;
  std::vector<proto::EpisodeResult>
      finished;                      // finished episodes without their traces, in finishing order
  std::vector<int> successes_after;  // successes counted after each of them
  std::optional<std::chrono::steady_clock::time_point> started;
  std::string quota_key;  // whom it counts against (its owner for jobs resumed from the store)
  std::map<int, std::string> running;  // episodes started and where (mirrored in info.running)
  std::shared_ptr<const proto::JobReport> report;
  // The task of episode `index`.
  const AreaTasks& AreaOf(int index, int* task_index) const;
};

}  // namespace gnbench
