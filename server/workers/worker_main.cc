// gnbench-worker: runs a server's episodes outside it, one at a time on a lease (the Workers
// service, proto/gnbench.proto). gnbench-server --executor slurm submits it as a Slurm job; it
// can as well be started by hand with a worker token.
//
//   gnbench-worker --server HOST:PORT [--token-file FILE] --maps DIR [--hidden-maps DIR]
//                  [--models DIR] [--weights-dir DIR] [--name NAME] [--retry-s 60]
//
// The token: --token-file (a file holding it), else $GNBENCH_WORKER_TOKEN. It loads each area on
// first use from its own --maps and checks it against the server's digest, as it does the models
// folder, so a worker with other files refuses rather than run different episodes. While an
// episode runs it renews the lease every third of lease_s; a worker killed mid-episode loses
// nothing (the lease expires and the episode runs elsewhere). It exits 0 after --max-episodes or
// --idle-exit-s, 2 when refused (bad token, other maps or models), 3 when the server cannot be
// reached for --retry-s.
#include <CLI/CLI.hpp>

#include "server/agents/builtin.h"
#include "server/workers/worker_loop.h"

int main(int argc, char** argv) {
  CLI::App app{"gnbench-worker: runs a gnbench-server's episodes on a lease"};
  gnbench::WorkerOptions o;
  o.models = gnbench::DefaultModelsDir();
  o.demo_maps = GNBENCH_DEMO_MAPS_DIR;
  app.add_option("--server", o.server, "the server's HOST:PORT")->required();
  app.add_option("--token-file", o.token_file,
                 "file holding the worker token (default: $GNBENCH_WORKER_TOKEN)");
  app.add_option("--maps", o.maps, "folder of area bundles, as the server's (repeatable)");
  app.add_option("--hidden-maps", o.hidden_maps, "the server's --hidden-maps folders (repeatable)");
  app.add_option("--models", o.models, "the built-in agents' weights, as the server's");
  app.add_option("--weights-dir", o.weights_dir,
                 "the server's --weights-dir (submissions' weights)");
  app.add_option("--name", o.name,
                 "how jobs show where an episode runs (default: 'slurm job ID (NODE)' under "
                 "Slurm, else 'worker HOST:PID')");
  app.add_option("--retry-s", o.retry_s, "how long to keep trying an unreachable server")
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--idle-exit-s", o.idle_exit_s, "exit after this long without work (0: never)")
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--max-episodes", o.max_episodes, "exit after this many episodes (0: no limit)")
      ->check(CLI::Range(0, 100000000));
  CLI11_PARSE(app, argc, argv);
  return gnbench::RunWorker(o);
}
