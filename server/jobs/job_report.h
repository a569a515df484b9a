#pragma once
// A finished job's report: per area exactly what gnbench-eval writes for the same spec
// (report.md, report.json, episodes.csv), plus the structured summary.
#include <vector>

#include "proto/gnbench.pb.h"
#include "server/jobs/job_spec.h"

namespace gnbench {

// `episodes`: the job's stored results by index (all present).
proto::JobReport BuildJobReport(const proto::JobInfo& job, const ExpandedJob& expanded,
                                const std::vector<proto::EpisodeResult>& episodes);

}  // namespace gnbench
