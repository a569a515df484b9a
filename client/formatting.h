#pragma once
// What the thin client prints: status lines, the watch progress, the jobs table, JUnit XML, and
// the parsing of task-list files into the proto.
#include <grpcpp/grpcpp.h>

#include <chrono>
#include <string>

#include "proto/gnbench.pb.h"

namespace gnbench::client {

// "INVALID_ARGUMENT: areas[0]: unknown area 'x'".
std::string StatusLine(const grpc::Status& s);
std::string StateName(proto::JobState s);
std::string JobsTable(const proto::ListJobsResponse& r);
// Where a job's episodes run now, one line ("  running: episode 3 on slurm job 12 (node1),
// episode 4 on local worker 1\n"), or "" when none runs.
std::string RunningLine(const proto::JobInfo& j);
// One test suite per area, one test case per episode; non-successes are failures.
std::string JUnitXml(const proto::JobReport& r);
// A gnbench task list (gnbench-eval's tasks.json). Throws std::invalid_argument naming `what`.
proto::TaskList ParseTaskList(const std::string& json, const std::string& what);

// The watch display: on a terminal a bar with the ETA redrawn in place, otherwise a line per event.
class Progress {
 public:
  explicit Progress(bool terminal) : terminal_(terminal) {}
  void Status(const proto::JobEvent& e);
  void Episode(const proto::JobEvent& e);
  void End(const proto::JobInfo& job);

 private:
  void Bar(const proto::JobEvent& e);
  bool terminal_;
  bool drew_ = false;
};

}  // namespace gnbench::client
