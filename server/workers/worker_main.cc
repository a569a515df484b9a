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
#include <grpcpp/grpcpp.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "proto/gnbench.grpc.pb.h"
#include "proto/status_name.h"
#include "server/agents/builtin.h"
#include "server/area/bundle.h"
#include "server/common/digest.h"
#include "server/eval/executor.h"
#include "server/eval/task.h"
#include "server/jobs/episode_codec.h"
#include "server/jobs/job_spec.h"

namespace {

using Clock = std::chrono::steady_clock;

void Say(const std::string& line) {
  std::fprintf(stderr, "gnbench-worker: %s\n", line.c_str());
  std::fflush(stderr);
}

bool Transient(grpc::StatusCode c) {
  return c == grpc::StatusCode::UNAVAILABLE || c == grpc::StatusCode::DEADLINE_EXCEEDED ||
         c == grpc::StatusCode::CANCELLED || c == grpc::StatusCode::RESOURCE_EXHAUSTED;
}

std::string Describe(const grpc::Status& s) {
  return std::string(gnbench::StatusCodeName(s.error_code())) + ": " + s.error_message();
}

// The areas this worker ran, loaded from its own folders and checked against the server's digest.
struct LoadedArea {
  gnbench::Area area;
  std::shared_ptr<const gnbench::CompiledScene> scene;
  std::string digest;
};

class Worker {
 public:
  Worker(std::string token, std::vector<std::string> maps, std::string models,
         std::string weights_dir)
      : token_(std::move(token)),
        maps_(std::move(maps)),
        models_(std::move(models)),
        weights_dir_(std::move(weights_dir)),
        agents_(gnbench::BuiltinAgents(models_)) {}

  void Authorize(grpc::ClientContext* ctx, double timeout_s) const {
    ctx->AddMetadata("authorization", "Bearer " + token_);
    ctx->set_deadline(std::chrono::system_clock::now() +
                      std::chrono::milliseconds(static_cast<long>(timeout_s * 1000)));
  }

  // The episode's record, or throws std::runtime_error saying why this worker cannot run it.
  gnbench::EpisodeRecord Run(const gnbench::proto::EpisodeLease& lease) {
    if (models_digest_.empty()) models_digest_ = gnbench::FolderDigest(models_);
    if (lease.models_digest() != models_digest_) {
      throw std::runtime_error("this worker's --models " + models_ +
                               " differs from the server's (models digest)");
    }
    LoadedArea& where = AreaFor(lease.area(), lease.area_digest());
    std::vector<gnbench::NavTask> tasks =
        gnbench::TasksFromJson(lease.task_json(), "the lease's task");
    if (tasks.size() != 1) throw std::runtime_error("the lease holds no single task");
    // A list's ids are positions; the lease's one task keeps its id in the job's list.
    const auto id = nlohmann::json::parse(lease.task_json())["tasks"][0]["id"];
    if (!id.is_number_integer()) throw std::runtime_error("the lease's task has no id");
    tasks[0].id = id.get<int>();
    const std::string key = lease.spec().agent() + "@" + lease.weights();
    auto& agent = agents_by_key_[key];
    if (!agent) {
      if (!lease.weights().empty() && weights_dir_.empty())
        throw std::runtime_error("the episode needs a submission's weights and no --weights-dir");
      agent = agents_.Make(
          gnbench::AgentSpec{lease.spec().agent(),
                             lease.weights().empty() ? "" : weights_dir_ + "/" + lease.weights()});
    }
    return executor_.Run({&where.area, where.scene}, tasks[0], *agent, lease.seed(),
                         gnbench::EpisodeOptionsOf(lease.spec()));
  }

 private:
  LoadedArea& AreaFor(const std::string& name, const std::string& digest) {
    auto it = areas_.find(name);
    if (it == areas_.end()) {
      const std::string yaml = gnbench::FindAreaYaml(maps_, name, "--maps");
      auto loaded = std::make_unique<LoadedArea>();
      loaded->area = gnbench::LoadArea(yaml);
      loaded->digest = gnbench::FilesDigest(gnbench::BundleFiles(loaded->area, yaml));
      loaded->scene = gnbench::CompiledScene::Compile(loaded->area);
      it = areas_.emplace(name, std::move(loaded)).first;
    }
    if (it->second->digest != digest) {
      throw std::runtime_error("this worker's copy of area " + name +
                               " differs from the server's (area digest)");
    }
    return *it->second;
  }

  std::string token_;
  std::vector<std::string> maps_;
  std::string models_, weights_dir_, models_digest_;
  gnbench::AgentRegistry agents_;
  std::map<std::string, std::unique_ptr<LoadedArea>> areas_;
  std::map<std::string, std::unique_ptr<gnbench::Agent>> agents_by_key_;
  gnbench::EpisodeExecutor executor_;
};

// Renews a lease every third of its time until stopped; `lost` once the server says it expired.
class Renewer {
 public:
  Renewer(gnbench::proto::Workers::Stub& stub, const Worker& worker, std::string lease,
          double lease_s)
      : thread_([this, &stub, &worker, lease = std::move(lease), lease_s] {
          std::unique_lock<std::mutex> lock(mu_);
          const auto every = std::chrono::milliseconds(static_cast<long>(lease_s * 1000 / 3));
          while (!cv_.wait_for(lock, every, [&] { return stop_; })) {
            lock.unlock();
            grpc::ClientContext ctx;
            worker.Authorize(&ctx, std::max(1.0, lease_s / 3));
            gnbench::proto::RenewRequest req;
            req.set_lease(lease);
            gnbench::proto::RenewResponse resp;
            const grpc::Status s = stub.Renew(&ctx, req, &resp);
            lock.lock();
            if (s.error_code() == grpc::StatusCode::NOT_FOUND) lost_ = true;
          }
        }) {}
  ~Renewer() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  bool lost() {
    std::lock_guard<std::mutex> lock(mu_);
    return lost_;
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  bool stop_ = false, lost_ = false;
  std::thread thread_;
};

std::string ReadToken(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument("--token-file: cannot read " + file);
  std::string token;
  in >> token;
  if (token.empty()) throw std::invalid_argument("--token-file: " + file + " is empty");
  return token;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gnbench-worker: runs a gnbench-server's episodes on a lease"};
  std::string server, token_file, name, weights_dir, models = gnbench::DefaultModelsDir();
  std::vector<std::string> maps, hidden_maps;
  double retry_s = 60, idle_exit_s = 0, wait_s = 10;
  int max_episodes = 0;
  app.add_option("--server", server, "the server's HOST:PORT")->required();
  app.add_option("--token-file", token_file,
                 "file holding the worker token (default: $GNBENCH_WORKER_TOKEN)");
  app.add_option("--maps", maps, "folder of area bundles, as the server's (repeatable)");
  app.add_option("--hidden-maps", hidden_maps, "the server's --hidden-maps folders (repeatable)");
  app.add_option("--models", models, "the built-in agents' weights, as the server's");
  app.add_option("--weights-dir", weights_dir, "the server's --weights-dir (submissions' weights)");
  app.add_option("--name", name,
                 "how jobs show where an episode runs (default: 'slurm job ID (NODE)' under "
                 "Slurm, else 'worker HOST:PID')");
  app.add_option("--retry-s", retry_s, "how long to keep trying an unreachable server")
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--idle-exit-s", idle_exit_s, "exit after this long without work (0: never)")
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--max-episodes", max_episodes, "exit after this many episodes (0: no limit)")
      ->check(CLI::Range(0, 100000000));
  CLI11_PARSE(app, argc, argv);
  if (idle_exit_s > 0) wait_s = std::min(wait_s, std::max(0.5, idle_exit_s / 2));
  std::string token;
  try {
    if (!token_file.empty()) {
      token = ReadToken(token_file);
    } else if (const char* t = std::getenv("GNBENCH_WORKER_TOKEN"); t && *t) {
      token = t;
    } else {
      throw std::invalid_argument("no token: give --token-file or set GNBENCH_WORKER_TOKEN");
    }
  } catch (const std::exception& e) {
    Say(e.what());
    return 2;
  }
  if (name.empty()) {
    char host[256] = {0};
    gethostname(host, sizeof host - 1);
    const char* job = std::getenv("SLURM_JOB_ID");
    const char* node = std::getenv("SLURMD_NODENAME");
    name = job ? "slurm job " + std::string(job) + " (" + (node ? node : host) + ")"
               : "worker " + std::string(host) + ":" + std::to_string(getpid());
  }
  for (const std::string& h : hidden_maps) maps.push_back(h);
  maps.push_back(GNBENCH_DEMO_MAPS_DIR);
  Worker worker(token, maps, models, weights_dir);
  auto channel = grpc::CreateChannel(server, grpc::InsecureChannelCredentials());
  auto stub = gnbench::proto::Workers::NewStub(channel);
  Say(name + ": serving " + server);
  auto last_contact = Clock::now(), last_work = Clock::now();
  double backoff = 0.2;
  int episodes = 0;
  // Retries a call while the server is unreachable, up to --retry-s since the last answer.
  auto reachable = [&](const grpc::Status& s) {
    if (s.ok() || !Transient(s.error_code())) {
      last_contact = Clock::now();
      backoff = 0.2;
      return true;
    }
    const double away = std::chrono::duration<double>(Clock::now() - last_contact).count();
    if (away > retry_s) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<long>(backoff * 1000)));
    backoff = std::min(5.0, backoff * 2);
    return true;
  };
  for (;;) {
    grpc::ClientContext ctx;
    worker.Authorize(&ctx, wait_s + 10);
    gnbench::proto::LeaseRequest req;
    req.set_worker(name);
    req.set_wait_s(wait_s);
    gnbench::proto::EpisodeLease lease;
    const grpc::Status s = stub->Lease(&ctx, req, &lease);
    if (!reachable(s)) {
      Say("the server " + server + " cannot be reached for " + std::to_string(int(retry_s)) +
          " s (" + Describe(s) + "); exiting");
      return 3;
    }
    if (!s.ok() && Transient(s.error_code())) continue;
    if (!s.ok()) {
      Say("lease refused: " + Describe(s));
      return 2;
    }
    if (lease.lease().empty()) {
      if (idle_exit_s > 0 &&
          std::chrono::duration<double>(Clock::now() - last_work).count() > idle_exit_s) {
        Say("no work for " + std::to_string(int(idle_exit_s)) + " s; exiting");
        return 0;
      }
      continue;
    }
    gnbench::proto::CompleteRequest done;
    done.set_lease(lease.lease());
    bool refused = false;
    const auto t0 = Clock::now();
    {
      Renewer renewer(*stub, worker, lease.lease(), lease.lease_s());
      try {
        *done.mutable_result() = gnbench::EncodeEpisode(worker.Run(lease), lease.index());
      } catch (const std::exception& e) {
        done.set_error(name + ": " + e.what());
        refused = true;
      }
    }
    for (;;) {
      grpc::ClientContext cctx;
      worker.Authorize(&cctx, 60);
      gnbench::proto::CompleteResponse resp;
      const grpc::Status c = stub->Complete(&cctx, done, &resp);
      if (!reachable(c)) {
        Say("the server " + server + " cannot be reached to return job " + lease.job() +
            " episode " + std::to_string(lease.index()) + "; exiting");
        return 3;
      }
      if (!c.ok() && Transient(c.error_code())) continue;
      if (c.error_code() == grpc::StatusCode::ABORTED) {
        Say("job " + lease.job() + " episode " + std::to_string(lease.index()) +
            ": result dropped by the server (" + c.error_message() + ")");
      } else if (!c.ok()) {
        Say("job " + lease.job() + " episode " + std::to_string(lease.index()) +
            ": result refused: " + Describe(c));
      }
      break;
    }
    if (refused) {
      Say("cannot run job " + lease.job() + " episode " + std::to_string(lease.index()) + ": " +
          done.error() + "; exiting");
      return 2;
    }
    last_work = Clock::now();
    Say("job " + lease.job() + " episode " + std::to_string(lease.index()) + ": " +
        done.result().outcome() + " (" +
        std::to_string(std::chrono::duration<double>(Clock::now() - t0).count()).substr(0, 5) +
        " s)");
    if (max_episodes > 0 && ++episodes >= max_episodes) return 0;
  }
}
