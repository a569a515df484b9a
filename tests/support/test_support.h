#pragma once
// Helpers shared by the test suites: where the data is, temporary folders, running binaries.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace gnbench::testing {

// The project root (GNBENCH_SOURCE_DIR, set by CTest).
std::filesystem::path SourceDir();
// The build folder (GNBENCH_BINARY_DIR, set by CTest).
std::filesystem::path BinaryDir();
// ../shared/graphnav-maps seen from the project root, or GNBENCH_MAPS_DIR when set.
std::filesystem::path SharedMapsDir();
bool HaveSharedMaps();
// The yaml of a shared area ("area_3").
std::string SharedYaml(const std::string& area);
std::string SharedTasks(const std::string& area);
// maps/demo/demo.yaml of the project.
std::string DemoYaml();
std::string DemoTasks();

// The four shared areas.
inline const std::vector<std::string> kSharedAreas = {"area_1", "area_3", "area_5b", "area_6"};

// A fresh empty folder under the system temp dir, removed by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// A child process started with its stdout on a pipe (e.g. gnbench-server); killed on destruction.
class ChildProcess {
 public:
  ChildProcess(const std::string& program, const std::vector<std::string>& args);
  ~ChildProcess();
  // The first stdout line containing `marker`, waiting up to `seconds`; empty on timeout or exit.
  std::string WaitForLine(const std::string& marker, double seconds);
  void Kill(int signal);
  int Wait();  // exit status (or 128 + signal)
  int pid() const { return pid_; }

 private:
  int pid_ = -1;
  int out_ = -1;
  std::string buffer_;
  bool reaped_ = false;
  int status_ = 0;
};

// A number of /proc/PID/status: ProcStatus(pid, "VmRSS") in kB, ProcStatus(pid, "Threads");
// -1 when absent.
long ProcStatus(int pid, const std::string& field);

// The bytes of a file ("" when it cannot be read).
std::string ReadFile(const std::filesystem::path& path);

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};
// Runs a shell command; its stderr joins the output unless `merge_stderr` is false.
CommandResult RunCommand(const std::string& command, bool merge_stderr = true);

// gnbench-server started on a free loopback port with `args` (plus --port 0); stopped with
// SIGTERM by the destructor unless it was killed before.
struct RunningServer {
  std::unique_ptr<ChildProcess> process;
  std::string address;  // HOST:PORT
};
RunningServer StartServer(const std::vector<std::string>& args);

}  // namespace gnbench::testing

// Skips the test, with the reason, when ../shared/graphnav-maps is absent.
#define GNBENCH_REQUIRE_SHARED_MAPS()                                                             \
  do {                                                                                            \
    if (!::gnbench::testing::HaveSharedMaps()) {                                                  \
      GTEST_SKIP() << "shared GraphNav maps not found at " << ::gnbench::testing::SharedMapsDir() \
                   << " (set GNBENCH_MAPS_DIR to the folder holding area_X.yaml)";                \
    }                                                                                             \
  } while (0)
