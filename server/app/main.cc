// gnbench-server: hosts the areas and runs benchmark jobs over gRPC: the Areas, Benchmark and
// RemoteAgent services, the Workers service for gnbench-worker (--executor slurm, --worker-tokens),
// standard health checking and server reflection. Prints
// "listening on HOST:PORT (N areas)" once it serves; --port 0 picks a free port. One log line per
// job event goes to stderr.
#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "server/agents/builtin.h"
#include "server/common/file_io.h"
#include "server/leaderboard/procgen.h"
#include "server/leaderboard/suite.h"
#include "server/service/areas_service.h"
#include "server/service/benchmark_service.h"
#include "server/service/leaderboard_service.h"
#include "server/service/worker_service.h"
#include "server/web/web_server.h"
#include "server/workers/slurm_pool.h"

namespace {
std::unique_ptr<grpc::Server> g_server;
gnbench::JobManager* g_jobs = nullptr;
void Stop(int) {
  // Shutdown from a signal handler is not safe in general; a detached thread does the work.
  std::thread([] {
    if (g_jobs) g_jobs->BeginShutdown();  // remote runs it cuts are recorded as cut by it
    if (g_server) g_server->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
  }).detach();
}

void Log(const std::string& line) {
  static std::mutex mu;
  std::lock_guard<std::mutex> lock(mu);
  char ts[32];
  const std::time_t t = std::time(nullptr);
  std::strftime(ts, sizeof ts, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  std::fprintf(stderr, "%s gnbench-server: %s\n", ts, line.c_str());
  std::fflush(stderr);
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gnbench-server: the gnbench benchmark server"};
  std::string host = "127.0.0.1", db = ":memory:", tokens_file, tls_cert, tls_key;
  int port = 0;
  int workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::string> maps;
  gnbench::ServerLimits limits;
  app.add_option("--host", host, "address to listen on (loopback by default)");
  app.add_option("--port", port, "port; 0 picks a free one and prints it")
      ->check(CLI::Range(0, 65535));
  app.add_option("--maps", maps,
                 "folder of area_X.yaml bundles (repeatable; the demo area is always there)");
  std::string models = gnbench::DefaultModelsDir();
  app.add_option("--models", models,
                 "folder of the built-in agents' weight files (default: $GNBENCH_MODELS, else "
                 "models/compact)");
  app.add_option("--db", db, "SQLite file of jobs and episodes (default: in memory, lost at exit)");
  app.add_option("--workers", workers,
                 "episode worker threads (default: the number of cores; 0: none, the episodes "
                 "run on gnbench-worker processes only)")
      ->check(CLI::Range(0, 256));
  std::string executor = "local", worker_tokens_file, slurm_partition, slurm_extra, slurm_address,
              slurm_log_dir;
  int slurm_workers = 1;
  double lease_s = 60;
  app.add_option("--executor", executor,
                 "local: the episodes run on the server's threads only; slurm: also on "
                 "--slurm-workers gnbench-worker jobs the server keeps submitted with sbatch")
      ->check(CLI::IsMember({"local", "slurm"}))
      ->capture_default_str();
  app.add_option("--slurm-workers", slurm_workers, "gnbench-worker jobs to keep on the cluster")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--slurm-partition", slurm_partition, "their partition (default: the cluster's)");
  app.add_option("--slurm-extra", slurm_extra,
                 "more sbatch options for them, split at spaces (e.g. '--time=12:00:00 --mem=4G')");
  app.add_option("--slurm-server-address", slurm_address,
                 "HOST:PORT the workers dial (default: --host and the bound port; give the "
                 "server's name when the workers run on other nodes)");
  app.add_option("--slurm-log-dir", slurm_log_dir,
                 "folder of the workers' output files (default: --db PATH.slurm, else a "
                 "temporary folder)");
  app.add_option("--worker-tokens", worker_tokens_file,
                 "file of 'NAME TOKEN' lines for gnbench-worker processes started by hand; these "
                 "tokens only lease episodes, users' tokens (--tokens) cannot");
  app.add_option("--lease-s", lease_s,
                 "seconds a worker's episode lease lasts unless renewed; an expired episode runs "
                 "again and its late result is dropped")
      ->check(CLI::Range(0.5, 86400.0))
      ->capture_default_str();
  app.add_option("--tokens", tokens_file,
                 "file of 'NAME TOKEN' lines; calls that start or stop work need a Bearer token");
  app.add_option("--tls-cert", tls_cert, "PEM certificate chain: serve TLS");
  app.add_option("--tls-key", tls_key, "PEM private key of --tls-cert");
  app.add_option("--max-tasks-per-job", limits.max_tasks_per_job, "episodes per job")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--max-jobs-per-owner", limits.max_active_jobs_per_owner,
                 "queued or running jobs per owner")
      ->check(CLI::Range(1, 100000));
  app.add_option("--max-image-side", limits.max_image_side, "largest depth image width or height")
      ->check(CLI::Range(1, 4096));
  app.add_option("--max-message-bytes", limits.max_message_bytes, "largest request accepted")
      ->check(CLI::Range(1024, 1 << 30));
  app.add_option("--max-remote-runs", limits.max_remote_runs,
                 "RemoteAgent.Run streams open at once, starting or running (each holds three "
                 "threads outside --workers); over it RESOURCE_EXHAUSTED")
      ->check(CLI::Range(1, 10000));
  app.add_option("--max-remote-runs-per-owner", limits.max_remote_runs_per_owner,
                 "of them, per owner (token name; peer address without --tokens)")
      ->check(CLI::Range(1, 10000));
  bool private_reads = false;
  app.add_flag("--private-reads", private_reads,
               "reading calls (jobs, watch, report) need a token and see only the caller's jobs");
  double start_timeout_s = limits.remote_start_timeout_ms / 1000.0;
  app.add_option("--remote-start-timeout-s", start_timeout_s,
                 "seconds a remote run's stream may wait for its 'start' message")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 3600.0));
  std::vector<std::string> hidden_maps;
  app.add_option("--hidden-maps", hidden_maps,
                 "folder of area bundles for the suites' hidden splits: they run only as "
                 "leaderboard submissions and nothing metric of them leaves the server "
                 "(repeatable)");
  bool procgen = false;
  app.add_flag("--procgen", procgen,
               "write the floors of the suites' procgen splits into --procgen-dir (or keep those "
               "written there before) and host them; without it those splits are unavailable");
  std::string procgen_dir;
  app.add_option("--procgen-dir", procgen_dir,
                 "where --procgen keeps the floors, a folder per suite and split (default: --db "
                 "PATH.procgen; a temporary folder, removed at exit, without --db)");
  std::string suites_dir = GNBENCH_SUITES_DIR;
  app.add_option("--suites", suites_dir, "folder of benchmark suites (NAME.yaml)")
      ->capture_default_str();
  gnbench::LeaderboardOptions board;
  app.add_option("--daily-submissions", board.daily_hidden,
                 "submissions per owner to a hidden split in any 24 hours (0: unlimited)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  app.add_option("--daily-submissions-public", board.daily_public,
                 "the same for public splits (0: unlimited)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  int http_port = -1;
  app.add_option("--http-port", http_port,
                 "serve the leaderboard's web page and JSON API on this port of --host (0: a free "
                 "one); prints 'http on HOST:PORT'")
      ->check(CLI::Range(0, 65535));
  std::string weights_dir;
  app.add_option("--weights-dir", weights_dir,
                 "where submissions' uploaded weight sets are kept (default: --db PATH.weights; "
                 "a temporary folder, removed at exit, without --db)");
  app.add_option("--max-weights-bytes", board.max_weights_bytes,
                 "the largest uploaded weight set (UploadWeights, in chunks)")
      ->capture_default_str()
      ->check(CLI::Range(int64_t{1}, int64_t{1} << 32));
  std::string secret_file;
  app.add_option("--leaderboard-secret", secret_file,
                 "file whose contents seed the hidden splits' random tasks (default: a secret "
                 "kept in --db)");
  CLI11_PARSE(app, argc, argv);
  limits.remote_start_timeout_ms = static_cast<int>(std::lround(start_timeout_s * 1000));
  const gnbench::AgentRegistry agents = gnbench::BuiltinAgents(models);
  try {
    if (tls_cert.empty() != tls_key.empty())
      throw std::invalid_argument("--tls-cert and --tls-key go together");
    maps.push_back(GNBENCH_DEMO_MAPS_DIR);
    const std::vector<gnbench::Suite> suites = gnbench::LoadSuites(suites_dir);
    gnbench::JobStore store(db);
    if (!secret_file.empty()) {
      board.secret = gnbench::ReadFile(secret_file, "--leaderboard-secret");
      if (board.secret.empty())
        throw std::invalid_argument("--leaderboard-secret: " + secret_file + " is empty");
    }
    if (board.secret.empty()) board.secret = store.Secret();
    // A folder beside --db (PATH.NAME), or without a database a temporary one (`scratch`,
    // removed at exit).
    auto beside_db = [&](const std::string& name, std::filesystem::path* scratch_out) {
      if (store.path() != ":memory:" && !store.path().empty()) return store.path() + "." + name;
      *scratch_out = std::filesystem::temp_directory_path() /
                     ("gnbench-" + name + "-" + std::to_string(::getpid()));
      return scratch_out->string();
    };
    struct RemoveScratch {
      std::filesystem::path dir;
      ~RemoveScratch() {
        std::error_code ec;
        if (!dir.empty()) std::filesystem::remove_all(dir, ec);
      }
    };
    // The procgen splits' floors: public ones join --maps, hidden ones are each their split's.
    std::vector<std::string> split_maps;
    RemoveScratch remove_procgen;
    if (procgen) {
      if (procgen_dir.empty()) procgen_dir = beside_db("procgen", &remove_procgen.dir);
      for (const gnbench::Suite& suite : suites) {
        for (const gnbench::SuiteSplit& split : suite.splits) {
          if (!split.procgen) continue;
          const gnbench::ProcgenFloors floors =
              gnbench::WriteProcgenFloors(suite, split, board.secret, procgen_dir, Log);
          (split.hidden ? split_maps : maps).push_back(floors.folder);
          board.procgen_areas[suite.name + "/" + split.name] = floors.areas;
          Log(suite.name + "/" + split.name + ": " + std::to_string(floors.areas.size()) +
              " floors " + (floors.written ? "written to " : "kept in ") + floors.folder);
        }
      }
    }
    const gnbench::AreaRegistry areas(maps, hidden_maps, split_maps);
    const gnbench::TokenTable tokens =
        tokens_file.empty() ? gnbench::TokenTable() : gnbench::TokenTable::Load(tokens_file);
    if (private_reads && !tokens.enabled())
      throw std::invalid_argument("--private-reads needs --tokens (reads are by token name)");
    const bool slurm = executor == "slurm";
    gnbench::TokenTable worker_tokens =
        worker_tokens_file.empty()
            ? gnbench::TokenTable()
            : gnbench::TokenTable::Load(worker_tokens_file, "--worker-tokens");
    if (const std::string n = worker_tokens.SharedName(tokens); !n.empty()) {
      throw std::invalid_argument("--worker-tokens: the token of " + n +
                                  " is also a user's token in --tokens; give workers their own");
    }
    std::string slurm_token;
    if (slurm) {
      // The server's own workers' token: derived from the secret kept in --db, so a server
      // restarted on its database is the one its running workers know; never written anywhere.
      slurm_token = gnbench::Sha256Hex({"gnbench-worker token", store.Secret()}).substr(0, 32);
      worker_tokens.Add("slurm", slurm_token);
    }
    if (workers == 0 && !worker_tokens.enabled()) {
      throw std::invalid_argument(
          "--workers 0 runs no episode here: give --executor slurm or --worker-tokens");
    }
    gnbench::TokenTable user_tokens = tokens;
    user_tokens.Refuse(worker_tokens,
                       "authorization: a worker token (--worker-tokens) can only lease episodes");
    worker_tokens.Refuse(tokens, "authorization: a user's token (--tokens) cannot lease episodes");
    std::filesystem::path scratch;  // the weights folder of a server without a database
    if (weights_dir.empty()) weights_dir = beside_db("weights", &scratch);
    std::filesystem::create_directories(weights_dir);
    board.weights_dir = weights_dir;
    RemoveScratch remove_scratch{scratch};
    gnbench::JobManager jobs(areas, agents, store, limits, workers, Log, weights_dir);
    // What workers check their models folder against (read only when there are workers).
    jobs.ConfigureLeases(lease_s,
                         worker_tokens.enabled() ? gnbench::FolderDigest(models) : std::string());
    jobs.Resume();
    g_jobs = &jobs;
    gnbench::Submissions submissions(
        suites, areas, agents, jobs, store,
        [&user_tokens](const std::string& name) { return user_tokens.HasName(name); }, limits,
        board);
    const gnbench::ServiceContext context{areas,  jobs,          user_tokens,
                                          limits, private_reads, &submissions};
    gnbench::AreasService areas_service(areas, limits.max_image_side);
    gnbench::BenchmarkService benchmark_service(context);
    gnbench::RemoteAgentService remote_service(context);
    gnbench::LeaderboardService leaderboard_service(context, submissions);
    gnbench::WorkerService worker_service(jobs, worker_tokens);
    grpc::EnableDefaultHealthCheckService(true);
    grpc::reflection::InitProtoReflectionServerBuilderPlugin();
    std::shared_ptr<grpc::ServerCredentials> credentials = grpc::InsecureServerCredentials();
    if (!tls_cert.empty()) {
      grpc::SslServerCredentialsOptions ssl;
      ssl.pem_key_cert_pairs.push_back(
          {gnbench::ReadFile(tls_key, "--tls-key"), gnbench::ReadFile(tls_cert, "--tls-cert")});
      credentials = grpc::SslServerCredentials(ssl);
    }
    grpc::ServerBuilder builder;
    int bound = 0;
    builder.AddListeningPort(host + ":" + std::to_string(port), credentials, &bound);
    builder.SetMaxReceiveMessageSize(limits.max_message_bytes);
    // The server's own thread budget: one per remote run, 64 for every other call (unary calls
    // and Watch streams); past it gRPC answers RESOURCE_EXHAUSTED rather than start a thread.
    grpc::ResourceQuota quota("gnbench-server");
    quota.SetMaxThreads(limits.max_remote_runs + 64);
    builder.SetResourceQuota(quota);
    builder.RegisterService(&areas_service);
    builder.RegisterService(&benchmark_service);
    builder.RegisterService(&remote_service);
    builder.RegisterService(&leaderboard_service);
    builder.RegisterService(&worker_service);
    g_server = builder.BuildAndStart();
    if (!g_server || bound == 0) {
      std::fprintf(stderr, "gnbench-server: cannot listen on %s:%d\n", host.c_str(), port);
      return 2;
    }
    gnbench::WebServer web(submissions);
    if (http_port >= 0) {
      const int http_bound = web.Start(host, http_port);
      std::printf("http on %s:%d\n", host.c_str(), http_bound);
    }
    std::unique_ptr<gnbench::SlurmPool> pool;
    std::filesystem::path slurm_scratch;
    if (slurm) {
      gnbench::SlurmOptions so;
      so.workers = slurm_workers;
      so.partition = slurm_partition;
      std::istringstream extra(slurm_extra);
      for (std::string w; extra >> w;) so.extra.push_back(w);
      char hostname[256] = {0};
      gethostname(hostname, sizeof hostname - 1);
      so.job_name = "gnbench-worker-" + std::string(hostname) + "-" + std::to_string(bound);
      if (slurm_log_dir.empty()) slurm_log_dir = beside_db("slurm", &slurm_scratch);
      std::filesystem::create_directories(slurm_log_dir);
      so.log_dir = std::filesystem::absolute(slurm_log_dir).string();
      const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
      so.worker_argv = {(std::filesystem::path(self).parent_path() / "gnbench-worker").string(),
                        "--server",
                        slurm_address.empty() ? host + ":" + std::to_string(bound) : slurm_address,
                        "--models",
                        std::filesystem::absolute(models).string(),
                        "--weights-dir",
                        std::filesystem::absolute(weights_dir).string()};
      for (const std::string& m : maps) {
        so.worker_argv.push_back("--maps");
        so.worker_argv.push_back(std::filesystem::absolute(m).string());
      }
      std::vector<std::string> worker_hidden = hidden_maps;
      worker_hidden.insert(worker_hidden.end(), split_maps.begin(), split_maps.end());
      for (const std::string& m : worker_hidden) {
        so.worker_argv.push_back("--hidden-maps");
        so.worker_argv.push_back(std::filesystem::absolute(m).string());
      }
      so.token = slurm_token;
      pool = std::make_unique<gnbench::SlurmPool>(so, Log);
    }
    std::signal(SIGTERM, Stop);
    std::signal(SIGINT, Stop);
    std::printf("listening on %s:%d (%zu areas%s, %d workers%s%s%s)\n", host.c_str(), bound,
                areas.Names().size(),
                areas.HiddenCount() == 0
                    ? ""
                    : (" + " + std::to_string(areas.HiddenCount()) + " hidden").c_str(),
                workers, slurm ? (", " + std::to_string(slurm_workers) + " on slurm").c_str() : "",
                tokens.enabled() ? ", tokens" : "", tls_cert.empty() ? "" : ", TLS");
    std::fflush(stdout);
    g_server->Wait();
    if (pool) pool->CancelAll();
    if (!slurm_scratch.empty()) {
      std::error_code ec;
      std::filesystem::remove_all(slurm_scratch, ec);
    }
    g_server.reset();
    g_jobs = nullptr;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gnbench-server: %s\n", e.what());
    return 2;
  }
  return 0;
}
