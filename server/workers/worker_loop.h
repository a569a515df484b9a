#pragma once
// gnbench-worker's loop: lease an episode from the server's Workers service, run it (renewing the
// lease every third of its time), return its result, again, until --max-episodes or --idle-exit-s.
#include <string>
#include <vector>

namespace gnbench {

struct WorkerOptions {
  std::string server;      // HOST:PORT
  std::string token_file;  // else $GNBENCH_WORKER_TOKEN
  std::string name;        // default: "slurm job ID (NODE)" under Slurm, else "worker HOST:PID"
  std::string weights_dir, models;
  std::vector<std::string> maps, hidden_maps;
  std::string demo_maps;  // always searched last
  double retry_s = 60, idle_exit_s = 0, wait_s = 10;
  int max_episodes = 0;
};

// The worker's exit code: 0 after --max-episodes or --idle-exit-s, 2 when refused (bad token,
// other maps or models), 3 when the server cannot be reached for --retry-s.
int RunWorker(WorkerOptions options);

}  // namespace gnbench
