#pragma once
// gnbench-server --executor slurm: keeps N gnbench-worker jobs queued or running on a Slurm
// cluster. Every few seconds it counts its jobs (squeue, by job name) and submits the missing ones
// (sbatch), so a worker that dies (scancel, kill -9, a node lost) is replaced, and a restarted
// server with the same job name finds and re-uses the workers still running. The workers reach
// the server over gRPC (server/service/worker_service.h) with the token passed to sbatch in the
// environment (GNBENCH_WORKER_TOKEN), never on a command line.
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace gnbench {

struct SlurmOptions {
  int workers = 1;                       // --slurm-workers
  std::string partition;                 // --slurm-partition (empty: the cluster's default)
  std::vector<std::string> extra;        // --slurm-extra, split at spaces: more sbatch options
  std::string job_name;                  // one per server: gnbench-worker-HOST-PORT
  std::string log_dir;                   // the workers' output files (worker-JOBID.log)
  std::vector<std::string> worker_argv;  // gnbench-worker and its arguments
  std::string token;                     // the workers' token
  double poll_s = 3;                     // how often the pool is counted
};

class SlurmPool {
 public:
  using Log = std::function<void(const std::string&)>;
  SlurmPool(SlurmOptions options, Log log);
  ~SlurmPool();  // stops counting; the jobs stay (CancelAll ends them)
  // Stops counting, then scancel of every job of the pool (the server is stopping).
  void CancelAll();
  // The pool's job ids now in Slurm's queue, pending or running (throws std::runtime_error
  // naming squeue's complaint).
  std::vector<std::string> Jobs() const;

 private:
  void Loop();
  void StopCounting();
  std::string Submit();  // sbatch of one worker: its job id
  SlurmOptions options_;
  Log log_;
  std::mutex mu_;
  std::condition_variable cv_;
  bool stopping_ = false;
  std::thread thread_;
};

// Runs `argv` (no shell), with `env` added to this process's environment, and returns its exit
// status (-1: could not start, or killed after `timeout_s`); its standard output goes to `out`,
// its standard error (or why it did not run) to `err`.
int RunProgram(const std::vector<std::string>& argv, const std::vector<std::string>& env,
               std::string* out, std::string* err, double timeout_s);

}  // namespace gnbench
