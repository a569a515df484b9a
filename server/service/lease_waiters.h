#pragma once
// Workers' lease polls that wait for work without holding a server thread. Workers.Lease runs on
// gRPC's callback API; a poll that finds no episode is parked here with its reactor. One thread
// hands out episodes as they are queued, to the parked polls in the order they came, and answers a
// poll with an empty lease at its deadline or once its client has gone. So idle workers, however
// many, leave the server's threads to users' calls (once, 80 idle workers took them all).
#include <grpcpp/grpcpp.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <thread>

#include "proto/gnbench.pb.h"
#include "server/jobs/job_engine.h"

namespace gnbench {

class LeaseWaiters {
 public:
  using Clock = std::chrono::steady_clock;
  struct Poll {
    grpc::ServerUnaryReactor* reactor = nullptr;
    grpc::CallbackServerContext* context = nullptr;
    std::string worker, holder;  // where it runs; the worker token's name
    proto::EpisodeLease* out = nullptr;
    Clock::time_point deadline;
  };

  explicit LeaseWaiters(JobEngine& jobs);
  ~LeaseWaiters();
  LeaseWaiters(const LeaseWaiters&) = delete;
  LeaseWaiters& operator=(const LeaseWaiters&) = delete;

  // Parks a poll until an episode comes or its deadline; after Stop, answers it UNAVAILABLE.
  void Park(Poll poll);
  // Answers every parked poll UNAVAILABLE (the server is stopping) and parks no more.
  void Stop();
  size_t parked() const;

 private:
  void Run();
  void Serve();   // hands queued episodes to the oldest polls
  void Expire();  // answers the polls past their deadline or cancelled

  JobEngine& jobs_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Poll> polls_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace gnbench
