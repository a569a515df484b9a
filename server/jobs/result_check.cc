#include "server/jobs/result_check.h"

#include <cmath>
#include <stdexcept>

#include "server/jobs/quote.h"

namespace gnbench {
namespace {

std::string Num(double v) {
  if (std::isnan(v)) return "NaN";
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// A finite number in [lo, hi], or what is wrong with it.
std::string InRange(const char* field, double v, double lo, double hi) {
  if (std::isfinite(v) && v >= lo && v <= hi) return "";
  return std::string("result.") + field + ": " + Num(v) + " is not in [" + Num(lo) + ", " +
         Num(hi) + "]";
}

}  // namespace

std::string CheckLeasedResult(const proto::EpisodeResult& r, int index, const Area& area,
                              const NavTask& task, const EpisodeOptions& options) {
  if (r.index() != index) {
    return "result.index: " + std::to_string(r.index()) + ", not the leased episode's " +
           std::to_string(index);
  }
  if (r.area() != area.name)
    return "result.area: " + Quote(r.area()) + ", not the leased episode's " + Quote(area.name);
  if (r.task_id() != task.id) {
    return "result.task_id: " + std::to_string(r.task_id()) + ", not the leased episode's " +
           std::to_string(task.id);
  }
  try {
    OutcomeFromName(r.outcome());
  } catch (const std::invalid_argument&) {
    return "result.outcome: " + Quote(r.outcome()) + " is not an outcome";
  }
  const ResolvedTask rt = ResolveTask(area, task);
  const int limit = StepLimit(options, rt.error.empty() ? rt.plan.length_m : 0.0);
  for (const std::string& wrong :
       {InRange("plan_completion", r.plan_completion(), 0.0, 1.0),
        InRange("steps", r.steps(), 0, limit), InRange("path_length", r.path_length(), 0, 1e9),
        InRange("sim_time", r.sim_time(), 0, 1e9), InRange("wall_time", r.wall_time(), 0, 1e9)}) {
    if (!wrong.empty()) return wrong;
  }
  return "";
}

}  // namespace gnbench
