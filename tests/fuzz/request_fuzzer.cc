// libFuzzer target: request validation. The input is a serialised JobSpec (the body of Submit and
// of a remote run's start), checked and expanded against the hosted areas exactly as the server
// does (ExpandJob, with its task checks): it may be refused with a status naming a field, never
// crash, hang or hit undefined behaviour. The areas: the demo, plus the shared maps when
// GNBENCH_MAPS_DIR names them.
#include <cstdint>
#include <cstdlib>
#include <memory>

#include "proto/gnbench.pb.h"
#include "server/jobs/job_spec.h"

namespace {

const gnbench::AreaRegistry& Areas() {
  static const auto* areas = [] {
    std::vector<std::string> folders = {GNBENCH_DEMO_MAPS_DIR};
    if (const char* m = std::getenv("GNBENCH_MAPS_DIR")) folders.push_back(m);
    return new gnbench::AreaRegistry(folders);
  }();
  return *areas;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  gnbench::proto::JobSpec spec;
  if (!spec.ParseFromArray(data, static_cast<int>(size))) return 0;
  gnbench::ServerLimits limits;
  limits.max_tasks_per_job = 200;  // the server's checks, at a size a fuzzer can run often
  gnbench::ExpandedJob out;
  const grpc::Status s = gnbench::ExpandJob(spec, Areas(), limits, nullptr, &out);
  if (s.ok() && out.total > limits.max_tasks_per_job) std::abort();  // a limit not kept
  if (!s.ok() && s.error_message().size() > 600) std::abort();       // an input echoed whole
  return 0;
}
