#pragma once
// What the server benchmarks share: gnbench-server as a child process (started on a free port,
// stopped with SIGTERM and reaped when its handle goes) and the seconds since a time point.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace gnbench {

// A number of /proc/PID/status ("VmRSS" in kB, "Threads"); -1 when absent.
inline long ProcStatus(pid_t pid, const std::string& field) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(field + ":", 0) == 0) return std::stol(line.substr(field.size() + 1));
  }
  return -1;
}

inline double Since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

struct Child {
  pid_t pid = -1;
  std::string address;       // gRPC HOST:PORT
  std::string http_address;  // with --http-port: the web page's HOST:PORT
  ~Child() {
    if (pid > 0) {
      kill(pid, SIGTERM);
      waitpid(pid, nullptr, 0);
    }
  }
};

// Starts `exe` with `args` and waits for its "listening on HOST:PORT" line (after "http on
// HOST:PORT" when it serves the page). `quiet`: the server's log (stderr) goes to /dev/null.
inline void StartServer(const std::filesystem::path& exe, const std::vector<std::string>& args,
                        Child* c, bool quiet = false) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe");
  c->pid = fork();
  if (c->pid == 0) {
    dup2(fds[1], 1);
    close(fds[0]);
    if (quiet) {
      const int null = open("/dev/null", O_WRONLY);
      if (null >= 0) dup2(null, 2);
    }
    std::vector<char*> argv = {const_cast<char*>(exe.c_str())};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  close(fds[1]);
  std::string out;
  char buf[256];
  while (out.find("listening on ") == std::string::npos ||
         out.find('\n', out.find("listening on ")) == std::string::npos) {
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n <= 0) throw std::runtime_error("gnbench-server did not start: " + out);
    out.append(buf, static_cast<size_t>(n));
  }
  close(fds[0]);
  const auto at = out.find("listening on ");
  c->address = out.substr(at + 13, out.find(' ', at + 13) - at - 13);
  if (const auto h = out.find("http on "); h != std::string::npos)
    c->http_address = out.substr(h + 8, out.find('\n', h) - h - 8);
}

}  // namespace gnbench
