#pragma once
// A split's standings: each finished submission's score (from its report and episodes), ranked by
// success rate, then plan completion, then age, with a 95% Wilson interval per row and, against
// the row below, the paired exact sign test of scripts/compare_reports (every submission of a
// split runs the same tasks, so episode i of one is episode i of the other).
#include <utility>
#include <vector>

#include "proto/gnbench.pb.h"

namespace gnbench {

// The 95% Wilson score interval of k successes in n (0, 0 when n is 0).
std::pair<double, double> WilsonInterval(int k, int n);
// Two-sided exact binomial test of a against b discordant pairs at p = 1/2 (1 when a + b is 0).
double SignTestP(int a, int b);

// The score of a finished job: its report's cells summed over areas, and its episodes' outcomes by
// index (an index without an episode counts as not solved).
proto::Score ScoreOf(const proto::JobReport& report,
                     const std::vector<proto::EpisodeResult>& episodes);

// Ranks (job, score) pairs of one split and digest into rows.
std::vector<proto::StandingRow> Rank(std::vector<std::pair<proto::JobInfo, proto::Score>> entries);

}  // namespace gnbench
