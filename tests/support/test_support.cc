#include "tests/support/test_support.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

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

std::string SharedYaml(const std::string& area) {
  return (SharedMapsDir() / (area + ".yaml")).string();
}
std::string SharedTasks(const std::string& area) {
  return (SharedMapsDir() / (area + "_tasks.json")).string();
}
std::string DemoYaml() { return (SourceDir() / "maps" / "demo" / "demo.yaml").string(); }
std::string DemoTasks() { return (SourceDir() / "maps" / "demo" / "demo_tasks.json").string(); }

TempDir::TempDir() {
  std::random_device rd;
  path_ = fs::temp_directory_path() /
          ("gnbench-test-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

ChildProcess::ChildProcess(const std::string& program, const std::vector<std::string>& args) {
  int fds[2];
  if (::pipe(fds) != 0) return;
  pid_ = ::fork();
  if (pid_ == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the test, even when it crashes
    ::dup2(fds[1], 1);
    ::close(fds[0]);
    ::close(fds[1]);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(program.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(program.c_str(), argv.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  out_ = fds[0];
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !reaped_) {
    Kill(SIGKILL);
    Wait();
  }
  if (out_ >= 0) ::close(out_);
}

std::string ChildProcess::WaitForLine(const std::string& marker, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    const size_t nl = buffer_.find('\n');
    if (nl != std::string::npos) {
      std::string line = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      if (line.find(marker) != std::string::npos) return line;
      continue;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          end - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0) return "";
    pollfd p{out_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left)) <= 0) return "";
    char buf[4096];
    const ssize_t n = ::read(out_, buf, sizeof(buf));
    if (n <= 0) return "";
    buffer_.append(buf, n);
  }
}

void ChildProcess::Kill(int signal) {
  if (pid_ > 0 && !reaped_) ::kill(pid_, signal);
}

int ChildProcess::Wait() {
  if (pid_ <= 0) return -1;
  if (!reaped_) {
    int status = 0;
    ::waitpid(pid_, &status, 0);
    reaped_ = true;
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  return status_;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CommandResult RunCommand(const std::string& command, bool merge_stderr) {
  CommandResult r;
  FILE* pipe = ::popen((command + (merge_stderr ? " 2>&1" : "")).c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

RunningServer StartServer(const std::vector<std::string>& args) {
  std::vector<std::string> all = {"--port", "0"};
  all.insert(all.end(), args.begin(), args.end());
  RunningServer s;
  s.process = std::make_unique<ChildProcess>((BinaryDir() / "gnbench-server").string(), all);
  const std::string line = s.process->WaitForLine("listening on", 120);
  if (line.empty()) return s;
  s.address = line.substr(line.find("listening on ") + 13);
  s.address = s.address.substr(0, s.address.find(' '));
  return s;
}

long ProcStatus(int pid, const std::string& field) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(field + ":", 0) == 0) return std::stol(line.substr(field.size() + 1));
  }
  return -1;
}

}  // namespace gnbench::testing
