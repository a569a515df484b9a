#include "server/leaderboard/standings.h"

#include <algorithm>
#include <cmath>

namespace gnbench {
namespace {

void Add(const proto::RateCell& c, proto::RateCell* into) {
  into->set_successes(into->successes() + c.successes());
  into->set_attempts(into->attempts() + c.attempts());
  if (into->attempts() > 0)
    into->set_rate(static_cast<double>(into->successes()) / into->attempts());
}

double Rate(const proto::Score& s) { return s.success().has_rate() ? s.success().rate() : 0.0; }

}  // namespace

std::pair<double, double> WilsonInterval(int k, int n) {
  if (n <= 0) return {0.0, 0.0};
  const double z = 1.959963984540054;
  const double p = static_cast<double>(k) / n;
  const double z2n = z * z / n;
  const double centre = (p + z2n / 2) / (1 + z2n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2n / (4.0 * n)) / (1 + z2n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double SignTestP(int a, int b) {
  const int n = a + b;
  if (n == 0) return 1.0;
  const int k = std::min(a, b);
  // sum_{i <= k} C(n, i) / 2^n in log space: exact enough for any n the server runs.
  double tail = 0;
  for (int i = 0; i <= k; ++i) {
    tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) -
                     n * std::log(2.0));
  }
  return std::min(1.0, 2.0 * tail);
}

proto::Score ScoreOf(const proto::JobReport& report,
                     const std::vector<proto::EpisodeResult>& episodes) {
  proto::Score s;
  *s.mutable_success() = report.success();
  double completion = 0;
  int weight = 0;
  for (const proto::AreaReport& a : report.areas()) {
    Add(a.success(), &(*s.mutable_per_area())[a.area()]);
    for (const auto& [b, cell] : a.per_behavior()) Add(cell, &(*s.mutable_per_behavior())[b]);
    for (const auto& [why, n] : a.failures()) (*s.mutable_failures())[why] += n;
    if (a.has_plan_completion()) {
      completion += a.plan_completion() * a.tasks();
      weight += a.tasks();
    }
  }
  if (weight > 0) s.set_plan_completion(completion / weight);
  const auto [lo, hi] = WilsonInterval(s.success().successes(), s.success().attempts());
  s.set_wilson_low(lo);
  s.set_wilson_high(hi);
  std::string outcomes(static_cast<size_t>(report.job().total()), '\0');
  for (const proto::EpisodeResult& e : episodes) {
    if (e.index() >= 0 && e.index() < static_cast<int>(outcomes.size()))
      outcomes[e.index()] = e.outcome() == "success" ? 1 : 0;
  }
  s.set_outcomes(outcomes);
  return s;
}

std::vector<proto::StandingRow> Rank(std::vector<std::pair<proto::JobInfo, proto::Score>> entries) {
  std::sort(entries.begin(), entries.end(), [](const auto& x, const auto& y) {
    if (Rate(x.second) != Rate(y.second)) return Rate(x.second) > Rate(y.second);
    const double px = x.second.plan_completion(), py = y.second.plan_completion();
    if (px != py) return px > py;
    if (x.first.created_unix() != y.first.created_unix())
      return x.first.created_unix() < y.first.created_unix();
    return x.first.id() < y.first.id();
  });
  std::vector<proto::StandingRow> rows;
  for (size_t i = 0; i < entries.size(); ++i) {
    proto::StandingRow r;
    // Equal scores share a rank.
    const bool tie = i > 0 && Rate(entries[i].second) == Rate(entries[i - 1].second) &&
                     entries[i].second.plan_completion() == entries[i - 1].second.plan_completion();
    r.set_rank(tie ? rows.back().rank() : static_cast<int>(i + 1));
    *r.mutable_job() = entries[i].first;
    *r.mutable_score() = entries[i].second;
    if (i + 1 < entries.size()) {
      const std::string& a = entries[i].second.outcomes();
      const std::string& b = entries[i + 1].second.outcomes();
      int only_a = 0, only_b = 0;
      for (size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
        only_a += a[k] == 1 && b[k] != 1;
        only_b += b[k] == 1 && a[k] != 1;
      }
      r.set_only_this(only_a);
      r.set_only_next(only_b);
      r.set_sign_test_p(SignTestP(only_a, only_b));
      r.set_better_than_next(only_a > only_b && r.sign_test_p() < 0.05);
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace gnbench
