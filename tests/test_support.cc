#include "tests/test_support.h"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <random>

namespace gnbench::testing {
namespace fs = std::filesystem;

fs::path SourceDir() {
  const char* s = std::getenv("GNBENCH_SOURCE_DIR");
  return s ? fs::path(s) : fs::current_path();
}

fs::path BinaryDir() {
  const char* s = std::getenv("GNBENCH_BINARY_DIR");
  return s ? fs::path(s) : fs::current_path();
}

fs::path SharedMapsDir() {
  if (const char* s = std::getenv("GNBENCH_MAPS_DIR")) return fs::path(s);
  return (SourceDir() / ".." / "shared" / "graphnav-maps").lexically_normal();
}

bool HaveSharedMaps() { return fs::exists(SharedMapsDir() / "area_3.yaml"); }

std::string SharedYaml(const std::string& area) { return (SharedMapsDir() / (area + ".yaml")).string(); }
std::string SharedTasks(const std::string& area) {
  return (SharedMapsDir() / (area + "_tasks.json")).string();
}
std::string DemoYaml() { return (SourceDir() / "maps" / "demo" / "demo.yaml").string(); }
std::string DemoTasks() { return (SourceDir() / "maps" / "demo" / "demo_tasks.json").string(); }

TempDir::TempDir() {
  std::random_device rd;
  path_ = fs::temp_directory_path() / ("gnbench-test-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

CommandResult RunCommand(const std::string& command) {
  CommandResult r;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace gnbench::testing
