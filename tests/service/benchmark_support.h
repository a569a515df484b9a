#pragma once
// What the Benchmark service's end-to-end tests share: the gnbench client and gnbench-eval run as
// processes.
#include <filesystem>
#include <string>

#include "tests/support/test_support.h"

namespace gnbench::benchmark_testing {

namespace fs = std::filesystem;
using testing::RunCommand;

inline std::string Gnbench(const std::string& address, const std::string& args, int* rc = nullptr,
                           bool merge = true) {
  const auto r = RunCommand(
      (testing::BinaryDir() / "gnbench").string() + " --server " + address + " " + args, merge);
  if (rc) *rc = r.exit_code;
  return r.output;
}

// gnbench-eval's report folder for the same spec.
inline fs::path EvalReport(const fs::path& dir, const std::string& args) {
  std::string maps =
      testing::HaveSharedMaps() ? " --maps " + testing::SharedMapsDir().string() : "";
  const auto r = RunCommand((testing::BinaryDir() / "gnbench-eval").string() + maps + " " + args +
                            " --no-pictures --out " + dir.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return dir;
}

inline std::string Trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

}  // namespace gnbench::benchmark_testing
