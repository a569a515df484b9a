#pragma once
// What the submissions' messages and summaries say (internal to server/leaderboard): times,
// durations, percentages, ordinals, and the refusals shared by its files.
#include <grpcpp/support/status.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <string>

#include "server/jobs/quote.h"

namespace gnbench::submission_text {

inline constexpr int64_t kDay = 24 * 3600;

inline grpc::Status Invalid(const std::string& m) {
  return {grpc::StatusCode::INVALID_ARGUMENT, m};
}

inline std::string Num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

inline std::string Utc(int64_t t) {
  char b[32];
  const std::time_t tt = static_cast<std::time_t>(t);
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&tt));
  return b;
}

inline std::string Duration(double s) {
  char b[32];
  if (s < 90) {
    std::snprintf(b, sizeof b, "%.0f s", std::max(1.0, s));
  } else if (s < 5400) {
    std::snprintf(b, sizeof b, "%.0f min", s / 60);
  } else {
    std::snprintf(b, sizeof b, "%.1f h", s / 3600);
  }
  return b;
}

inline std::string Percent(int k, int n) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f%%", n > 0 ? 100.0 * k / n : 0.0);
  return b;
}

inline std::string Ordinal(int n) {
  const char* suffix = "th";
  if (n % 100 < 11 || n % 100 > 13) {
    if (n % 10 == 1) suffix = "st";
    if (n % 10 == 2) suffix = "nd";
    if (n % 10 == 3) suffix = "rd";
  }
  return std::to_string(n) + suffix;
}

inline bool GraphNavArchitecture(const std::string& agent) {
  return agent == "gtl" || agent == "graphnav" || agent == "graphnav_pf";
}

inline grpc::Status NotGraphNav(const std::string& field, const std::string& agent) {
  return Invalid(field +
                 ": weights are only for the agents gtl, graphnav and graphnav_pf (the GraphNav "
                 "architecture), not " +
                 Quote(agent));
}

}  // namespace gnbench::submission_text
