#pragma once
// The remote agent's server side: an Agent whose commands arrive on a RemoteAgent.Run stream
// (proto/gnbench.proto). Each observation goes to the client through the Outbox, the client's
// action comes back through the Mailbox; the episode itself runs in the one executor
// (RunRemoteEpisodes below), like every other episode.
#include <grpcpp/grpcpp.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <thread>

#include "proto/gnbench.grpc.pb.h"
#include "server/eval/agent.h"
#include "server/eval/episode.h"
#include "server/jobs/job_engine.h"
#include "server/service/agent_stream.h"

namespace gnbench {

// The client's actions, read on a thread of their own so that waiting for one has a deadline.
class Mailbox {
 public:
  void Push(const proto::RemoteAction& a) {
    std::lock_guard<std::mutex> lock(mu_);
    actions_.push_back(a);
    cv_.notify_all();
  }
  void Close(const std::string& why) {
    std::lock_guard<std::mutex> lock(mu_);
    if (closed_.empty()) closed_ = why;
    cv_.notify_all();
  }
  // The action for (episode, step); stale ones are dropped. Empty `why` when it came.
  bool Wait(int episode, int step, std::chrono::steady_clock::time_point deadline,
            proto::RemoteAction* out, std::string* why) {
    std::unique_lock<std::mutex> lock(mu_);
    for (;;) {
      while (!actions_.empty()) {
        const proto::RemoteAction a = actions_.front();
        actions_.pop_front();
        if (a.episode() == episode && a.step() == step) {
          *out = a;
          return true;
        }
      }
      if (!closed_.empty()) {
        *why = closed_;
        return false;
      }
      if (cv_.wait_until(lock, deadline) == std::cv_status::timeout && actions_.empty()) {
        *why = "agent timeout";
        return false;
      }
    }
  }
  std::string closed() {
    std::lock_guard<std::mutex> lock(mu_);
    return closed_;
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<proto::RemoteAction> actions_;
  std::string closed_;
};

// Messages to the client, written on a thread of their own: a client that does not read never
// blocks the episode loop.
class Outbox {
 public:
  explicit Outbox(AgentStream* stream) : stream_(stream), thread_([this] { Loop(); }) {}
  ~Outbox() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
      cv_.notify_all();
    }
    thread_.join();
  }
  void Send(proto::ServerMessage m) {
    std::lock_guard<std::mutex> lock(mu_);
    queue_.push_back(std::move(m));
    cv_.notify_all();
  }
  bool broken() {
    std::lock_guard<std::mutex> lock(mu_);
    return broken_;
  }
  // Waits until everything queued was written (true) or the deadline passed.
  bool Drain(std::chrono::steady_clock::time_point deadline) {
    std::unique_lock<std::mutex> lock(mu_);
    return cv_.wait_until(lock, deadline, [&] {
      return (queue_.empty() && !writing_) || broken_;
    }) && !broken_;
  }

 private:
  void Loop() {
    std::unique_lock<std::mutex> lock(mu_);
    for (;;) {
      cv_.wait(lock, [&] { return stop_ || !queue_.empty(); });
      if (queue_.empty()) return;
      proto::ServerMessage m = std::move(queue_.front());
      queue_.pop_front();
      writing_ = true;
      lock.unlock();
      const bool ok = broken_ ? false : stream_->Write(m);
      lock.lock();
      writing_ = false;
      if (!ok) broken_ = true;
      cv_.notify_all();
    }
  }
  AgentStream* stream_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<proto::ServerMessage> queue_;
  bool stop_ = false, writing_ = false, broken_ = false;
  std::thread thread_;
};

// The Agent the executor drives: each observation goes to the client, the answer comes back within
// the step deadline; otherwise Act throws AgentFailure ("agent timeout", "client disconnected").
class RemoteAgent final : public Agent {
 public:
  RemoteAgent(std::string name, Mailbox& mailbox, Outbox& outbox, std::chrono::milliseconds timeout,
              double clip)
      : name_(std::move(name)),
        mailbox_(mailbox),
        outbox_(outbox),
        timeout_(timeout),
        clip_(clip) {}
  std::string name() const override { return name_; }
  AgentNeeds needs() const override { return {.depth = true}; }
  void Reset(const EpisodeContext&) override {}
  void SetEpisode(int episode) { episode_ = episode; }
  Action Act(const Observation& obs) override;

 private:
  std::string name_;
  Mailbox& mailbox_;
  Outbox& outbox_;
  std::chrono::milliseconds timeout_;
  double clip_;
  int episode_ = 0;
};

// Runs a remote run's episodes in order through the executor: before each, the episode message
// (its task and plan); after it, the stored result. Stops when the job is cancelled or the client
// goes. Returns "" when every episode ran, else why the run ended ("cancelled", "client
// disconnected", "storage": an episode could not be stored and the run has failed).
std::string RunRemoteEpisodes(const AreaRegistry& areas, JobEngine& jobs,
                              const std::shared_ptr<Job>& job, const EpisodeOptions& options,
                              Mailbox& mailbox, Outbox& outbox, RemoteAgent& agent);

}  // namespace gnbench
