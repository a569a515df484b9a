#include "server/workers/slurm_pool.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace gnbench {
namespace {

// Single quotes for a POSIX shell (sbatch --wrap runs the command with sh).
std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string FirstLine(const std::string& s) {
  std::string line = s.substr(0, s.find('\n'));
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  return line;
}

}  // namespace

int RunProgram(const std::vector<std::string>& argv, const std::vector<std::string>& env,
               std::string* out, std::string* err, double timeout_s) {
  int out_pipe[2], err_pipe[2];
  if (pipe2(out_pipe, O_CLOEXEC) != 0) return -1;
  if (pipe2(err_pipe, O_CLOEXEC) != 0) {
    close(out_pipe[0]);
    close(out_pipe[1]);
    return -1;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], 2);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::vector<std::string> env_copy;
  for (char** e = environ; *e; ++e) env_copy.emplace_back(*e);
  for (const std::string& e : env) env_copy.push_back(e);
  std::vector<char*> envp;
  for (std::string& e : env_copy) envp.push_back(e.data());
  envp.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  close(out_pipe[1]);
  close(err_pipe[1]);
  if (rc != 0) {
    close(out_pipe[0]);
    close(err_pipe[0]);
    if (err) *err = argv[0] + ": cannot start: " + std::string(strerror(rc));
    return -1;
  }
  std::string o, e;
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  int open_fds = 2;
  char buf[4096];
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<long>(timeout_s * 1000));
  bool timed_out = false;
  while (open_fds > 0) {
    const long left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0) {  // a command that hangs (a controller that does not answer) is killed
      kill(pid, SIGKILL);
      timed_out = true;
      break;
    }
    const int ready = poll(fds, 2, static_cast<int>(std::min<long>(left, 1000)));
    if (ready < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        (i == 0 ? o : e).append(buf, static_cast<size_t>(n));
      } else {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  for (pollfd& f : fds) {
    if (f.fd >= 0) close(f.fd);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (out) *out = o;
  if (err)
    *err = timed_out ? argv[0] + ": no answer in " + std::to_string(int(timeout_s)) + " s" : e;
  if (timed_out) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

SlurmPool::SlurmPool(SlurmOptions options, Log log)
    : options_(std::move(options)), log_(std::move(log)) {
  thread_ = std::thread([this] { Loop(); });
}

SlurmPool::~SlurmPool() { StopCounting(); }

void SlurmPool::StopCounting() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

std::vector<std::string> SlurmPool::Jobs() const {
  std::string out, err;
  const int rc = RunProgram(
      {"squeue", "-h", "-n", options_.job_name, "-t", "PENDING,RUNNING,CONFIGURING", "-o", "%i"},
      {}, &out, &err, 30);
  if (rc != 0) throw std::runtime_error("squeue: " + FirstLine(err.empty() ? out : err));
  std::vector<std::string> ids;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) ids.push_back(line);
  }
  return ids;
}

std::string SlurmPool::Submit() {
  std::string wrap = "exec";
  for (const std::string& a : options_.worker_argv) wrap += " " + ShellQuote(a);
  std::vector<std::string> argv = {
      "sbatch",      "--parsable",        "--job-name=" + options_.job_name,
      "--ntasks=1",  "--cpus-per-task=1", "--output=" + options_.log_dir + "/worker-%j.log",
      "--export=ALL"};
  if (!options_.partition.empty()) argv.push_back("--partition=" + options_.partition);
  for (const std::string& e : options_.extra) argv.push_back(e);
  argv.push_back("--wrap=" + wrap);
  std::string out, err;
  const int rc = RunProgram(argv, {"GNBENCH_WORKER_TOKEN=" + options_.token}, &out, &err, 30);
  if (rc != 0) throw std::runtime_error("sbatch: " + FirstLine(err.empty() ? out : err));
  return FirstLine(out).substr(0, FirstLine(out).find(';'));  // "ID" or "ID;cluster"
}

void SlurmPool::Loop() {
  std::string last_error;
  std::unique_lock<std::mutex> lock(mu_);
  while (!stopping_) {
    lock.unlock();
    try {
      const std::vector<std::string> jobs = Jobs();
      for (int i = static_cast<int>(jobs.size()); i < options_.workers; ++i) {
        const std::string id = Submit();
        log_("slurm: submitted worker job " + id + " (" + std::to_string(i + 1) + " of " +
             std::to_string(options_.workers) + ", " + options_.job_name + ")");
      }
      if (!last_error.empty()) log_("slurm: the cluster answers again");
      last_error.clear();
    } catch (const std::exception& e) {
      if (e.what() != last_error) log_(std::string("slurm: ") + e.what() + "; retrying");
      last_error = e.what();
    }
    lock.lock();
    cv_.wait_for(lock, std::chrono::milliseconds(static_cast<long>(options_.poll_s * 1000)),
                 [&] { return stopping_; });
  }
}

void SlurmPool::CancelAll() {
  StopCounting();  // no worker is submitted after the cancel
  std::string out, err;
  if (RunProgram({"scancel", "-n", options_.job_name}, {}, &out, &err, 15) != 0)
    log_("slurm: scancel -n " + options_.job_name + ": " + FirstLine(err));
  else
    log_("slurm: cancelled the worker jobs (" + options_.job_name + ")");
}

}  // namespace gnbench
