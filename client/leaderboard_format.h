#pragma once
// What the thin client prints of the leaderboard: the suites, a split's standings (markdown, JSON
// or CSV) and one submission.
#include <string>

#include "proto/gnbench.pb.h"

namespace gnbench::client {

std::string SuitesTable(const proto::ListSuitesResponse& r);
// format: "md", "json" (protobuf's JSON mapping of the response) or "csv".
std::string StandingsText(const proto::StandingsResponse& r, const std::string& format);
std::string SubmissionText(const proto::GetSubmissionResponse& r);
std::string SubmissionsTable(const proto::ListSubmissionsResponse& r);

}  // namespace gnbench::client
