#include "server/workers/worker_loop.h"

#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <optional>
#include <thread>

#include "proto/gnbench.grpc.pb.h"
#include "proto/status_name.h"
#include "server/jobs/episode_codec.h"
#include "server/workers/episode_runner.h"

namespace gnbench {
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
  return std::string(StatusCodeName(s.error_code())) + ": " + s.error_message();
}

// Renews a lease every third of its time until stopped; `lost` once the server says it expired.
class Renewer {
 public:
  Renewer(proto::Workers::Stub& stub, const EpisodeRunner& runner, std::string lease,
          double lease_s)
      : thread_([this, &stub, &runner, lease = std::move(lease), lease_s] {
          std::unique_lock<std::mutex> lock(mu_);
          const auto every = std::chrono::milliseconds(static_cast<long>(lease_s * 1000 / 3));
          while (!cv_.wait_for(lock, every, [&] { return stop_; })) {
            lock.unlock();
            grpc::ClientContext ctx;
            runner.Authorize(&ctx, std::max(1.0, lease_s / 3));
            proto::RenewRequest req;
            req.set_lease(lease);
            proto::RenewResponse resp;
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

std::string TokenOf(const WorkerOptions& o) {
  if (!o.token_file.empty()) return ReadToken(o.token_file);
  if (const char* t = std::getenv("GNBENCH_WORKER_TOKEN"); t && *t) return t;
  throw std::invalid_argument("no token: give --token-file or set GNBENCH_WORKER_TOKEN");
}

std::string DefaultName() {
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  const char* job = std::getenv("SLURM_JOB_ID");
  const char* node = std::getenv("SLURMD_NODENAME");
  return job ? "slurm job " + std::string(job) + " (" + (node ? node : host) + ")"
             : "worker " + std::string(host) + ":" + std::to_string(getpid());
}

class Loop {
 public:
  Loop(const WorkerOptions& o, EpisodeRunner& runner)
      : o_(o),
        runner_(runner),
        stub_(proto::Workers::NewStub(
            grpc::CreateChannel(o.server, grpc::InsecureChannelCredentials()))) {}
  int Run();

 private:
  // Retries a call while the server is unreachable, up to --retry-s since the last answer.
  bool Reachable(const grpc::Status& s);
  // Runs a leased episode and returns its result; an exit code when the worker must stop.
  std::optional<int> RunLeased(const proto::EpisodeLease& lease);
  std::optional<int> Return(const proto::EpisodeLease& lease, const proto::CompleteRequest& done);

  const WorkerOptions& o_;
  EpisodeRunner& runner_;
  std::unique_ptr<proto::Workers::Stub> stub_;
  Clock::time_point last_contact_ = Clock::now(), last_work_ = Clock::now();
  double backoff_ = 0.2;
  int episodes_ = 0;
};

bool Loop::Reachable(const grpc::Status& s) {
  if (s.ok() || !Transient(s.error_code())) {
    last_contact_ = Clock::now();
    backoff_ = 0.2;
    return true;
  }
  const double away = std::chrono::duration<double>(Clock::now() - last_contact_).count();
  if (away > o_.retry_s) return false;
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<long>(backoff_ * 1000)));
  backoff_ = std::min(5.0, backoff_ * 2);
  return true;
}

int Loop::Run() {
  Say(o_.name + ": serving " + o_.server);
  for (;;) {
    grpc::ClientContext ctx;
    runner_.Authorize(&ctx, o_.wait_s + 10);
    proto::LeaseRequest req;
    req.set_worker(o_.name);
    req.set_wait_s(o_.wait_s);
    proto::EpisodeLease lease;
    const grpc::Status s = stub_->Lease(&ctx, req, &lease);
    if (!Reachable(s)) {
      Say("the server " + o_.server + " cannot be reached for " + std::to_string(int(o_.retry_s)) +
          " s (" + Describe(s) + "); exiting");
      return 3;
    }
    if (!s.ok() && Transient(s.error_code())) continue;
    if (!s.ok()) {
      Say("lease refused: " + Describe(s));
      return 2;
    }
    if (lease.lease().empty()) {
      if (o_.idle_exit_s > 0 &&
          std::chrono::duration<double>(Clock::now() - last_work_).count() > o_.idle_exit_s) {
        Say("no work for " + std::to_string(int(o_.idle_exit_s)) + " s; exiting");
        return 0;
      }
      continue;
    }
    if (const std::optional<int> rc = RunLeased(lease)) return *rc;
  }
}

std::optional<int> Loop::RunLeased(const proto::EpisodeLease& lease) {
  proto::CompleteRequest done;
  done.set_lease(lease.lease());
  bool refused = false;
  const auto t0 = Clock::now();
  {
    Renewer renewer(*stub_, runner_, lease.lease(), lease.lease_s());
    try {
      *done.mutable_result() = EncodeEpisode(runner_.Run(lease), lease.index());
    } catch (const std::exception& e) {
      done.set_error(o_.name + ": " + e.what());
      refused = true;
    }
  }
  if (const std::optional<int> rc = Return(lease, done)) return rc;
  if (refused) {
    Say("cannot run job " + lease.job() + " episode " + std::to_string(lease.index()) + ": " +
        done.error() + "; exiting");
    return 2;
  }
  last_work_ = Clock::now();
  Say("job " + lease.job() + " episode " + std::to_string(lease.index()) + ": " +
      done.result().outcome() + " (" +
      std::to_string(std::chrono::duration<double>(Clock::now() - t0).count()).substr(0, 5) +
      " s)");
  if (o_.max_episodes > 0 && ++episodes_ >= o_.max_episodes) return 0;
  return std::nullopt;
}

std::optional<int> Loop::Return(const proto::EpisodeLease& lease,
                                const proto::CompleteRequest& done) {
  for (;;) {
    grpc::ClientContext cctx;
    runner_.Authorize(&cctx, 60);
    proto::CompleteResponse resp;
    const grpc::Status c = stub_->Complete(&cctx, done, &resp);
    if (!Reachable(c)) {
      Say("the server " + o_.server + " cannot be reached to return job " + lease.job() +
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
    return std::nullopt;
  }
}

}  // namespace

int RunWorker(WorkerOptions o) {
  if (o.idle_exit_s > 0) o.wait_s = std::min(o.wait_s, std::max(0.5, o.idle_exit_s / 2));
  std::string token;
  try {
    token = TokenOf(o);
  } catch (const std::exception& e) {
    Say(e.what());
    return 2;
  }
  if (o.name.empty()) o.name = DefaultName();
  std::vector<std::string> maps = o.maps;
  for (const std::string& h : o.hidden_maps) maps.push_back(h);
  maps.push_back(o.demo_maps);
  EpisodeRunner runner(token, maps, o.models, o.weights_dir);
  return Loop(o, runner).Run();
}

}  // namespace gnbench
