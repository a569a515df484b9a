#pragma once
// What every handler of the Benchmark and RemoteAgent services works with.
#include "server/service/area_registry.h"
#include "server/service/auth.h"
#include "server/service/job_manager.h"
#include "server/service/job_spec.h"

namespace gnbench {

struct ServiceContext {
  const AreaRegistry& areas;
  JobManager& jobs;
  const TokenTable& tokens;
  const ServerLimits& limits;
};

}  // namespace gnbench
