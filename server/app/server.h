#pragma once
// gnbench-server put together: the job engine, the leaderboard, the gRPC services, the web page
// and the Slurm pool, made from a ServerOptions. Create builds every part (and throws
// std::invalid_argument or std::runtime_error naming the flag or file at fault); Start listens
// (gRPC, then the web page when asked for, then the Slurm pool); Wait serves until Shutdown and
// then stops what Start started. The parts are destroyed in the reverse order of their making.
#include <grpcpp/grpcpp.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "server/agents/registry.h"
#include "server/app/server_options.h"
#include "server/jobs/area_registry.h"
#include "server/jobs/job_manager.h"
#include "server/jobs/job_store.h"
#include "server/leaderboard/submissions.h"
#include "server/leaderboard/suite.h"
#include "server/service/areas_service.h"
#include "server/service/auth.h"
#include "server/service/benchmark_service.h"
#include "server/service/leaderboard_service.h"
#include "server/service/service_context.h"
#include "server/service/worker_service.h"
#include "server/web/web_server.h"
#include "server/workers/slurm_pool.h"

namespace gnbench {

class Server {
 public:
  using Log = std::function<void(const std::string&)>;
  static std::unique_ptr<Server> Create(ServerOptions options, Log log);
  ~Server();
  // Listens and starts the web page and the Slurm pool; prints "http on HOST:PORT" for the web
  // page. Throws std::runtime_error "cannot listen on HOST:PORT".
  void Start();
  // "listening on HOST:PORT (N areas, ...)", what gnbench-server prints once it serves.
  std::string ListeningLine() const;
  // Serves until Shutdown, then cancels the Slurm workers and stops serving.
  void Wait();
  // From any thread (a signal's): remote runs it cuts are recorded as cut by the shutdown, and
  // calls in flight get two seconds.
  void Shutdown();
  int port() const { return bound_; }

 private:
  // A folder made for a server without a database, removed with it.
  struct Scratch {
    std::filesystem::path dir;
    ~Scratch();
  };
  Server(ServerOptions options, Log log);
  // A folder beside --db (PATH.NAME), or without a database a temporary one in `scratch`.
  std::string BesideDb(const std::string& name, Scratch* scratch) const;
  void LoadSecret();
  void WriteProcgenFloors();
  void LoadTokens();
  void MakeJobsAndServices();
  void StartSlurmPool();

  ServerOptions o_;
  Log log_;
  AgentRegistry agents_;
  std::vector<Suite> suites_;
  std::unique_ptr<JobStore> store_;
  Scratch procgen_scratch_;
  std::vector<std::string> split_maps_;  // the hidden procgen splits' floors
  std::unique_ptr<const AreaRegistry> areas_;
  TokenTable tokens_, worker_tokens_, user_tokens_;
  std::string slurm_token_;
  Scratch weights_scratch_;
  std::unique_ptr<JobManager> jobs_;
  std::unique_ptr<Submissions> submissions_;
  std::unique_ptr<const ServiceContext> context_;
  std::unique_ptr<AreasService> areas_service_;
  std::unique_ptr<BenchmarkService> benchmark_service_;
  std::unique_ptr<RemoteAgentService> remote_service_;
  std::unique_ptr<LeaderboardService> leaderboard_service_;
  std::unique_ptr<WorkerService> worker_service_;
  std::unique_ptr<grpc::Server> grpc_;
  int bound_ = 0;
  std::unique_ptr<WebServer> web_;
  Scratch slurm_scratch_;
  std::unique_ptr<SlurmPool> pool_;
};

}  // namespace gnbench
