#include "server/service/lease_waiters.h"

#include <algorithm>

namespace gnbench {

namespace {
const grpc::Status kStopping(grpc::StatusCode::UNAVAILABLE, "lease: the server is stopping");
}  // namespace

LeaseWaiters::LeaseWaiters(JobEngine& jobs) : jobs_(jobs), thread_([this] { Run(); }) {}

LeaseWaiters::~LeaseWaiters() { Stop(); }

void LeaseWaiters::Park(Poll poll) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!stop_) {
      polls_.push_back(std::move(poll));
      cv_.notify_all();
      return;
    }
  }
  poll.reactor->Finish(kStopping);
}

void LeaseWaiters::Stop() {
  std::deque<Poll> left;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (stop_) return;
    stop_ = true;
    cv_.notify_all();
  }
  if (thread_.joinable()) thread_.join();
  {
    std::lock_guard<std::mutex> lock(mu_);
    left.swap(polls_);
  }
  for (Poll& p : left) p.reactor->Finish(kStopping);
}

size_t LeaseWaiters::parked() const {
  std::lock_guard<std::mutex> lock(mu_);
  return polls_.size();
}

void LeaseWaiters::Run() {
  for (;;) {
    Clock::time_point next;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [&] { return stop_ || !polls_.empty(); });
      if (stop_) return;
      next = polls_.front().deadline;
      for (const Poll& p : polls_) next = std::min(next, p.deadline);
    }
    // Until work comes, the nearest deadline, or 100 ms (a client gone is noticed by then).
    const auto wait =
        std::clamp(std::chrono::duration_cast<std::chrono::milliseconds>(next - Clock::now()),
                   std::chrono::milliseconds(0), std::chrono::milliseconds(100));
    if (jobs_.WaitForWork(wait)) Serve();
    Expire();
  }
}

void LeaseWaiters::Serve() {
  for (;;) {
    Poll p;
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (polls_.empty() || stop_) return;
      p = std::move(polls_.front());
      polls_.pop_front();
    }
    if (p.context->IsCancelled()) {
      p.reactor->Finish(grpc::Status::CANCELLED);
      continue;
    }
    const grpc::Status s = jobs_.Lease(p.worker, p.holder, std::chrono::milliseconds(0), p.out);
    if (s.ok() && p.out->lease().empty()) {  // taken by another: this one waits on, first
      std::lock_guard<std::mutex> lock(mu_);
      polls_.push_front(std::move(p));
      return;
    }
    p.reactor->Finish(s);
  }
}

void LeaseWaiters::Expire() {
  std::deque<Poll> done;
  {
    std::lock_guard<std::mutex> lock(mu_);
    const Clock::time_point now = Clock::now();
    for (auto it = polls_.begin(); it != polls_.end();) {
      if (it->deadline <= now || it->context->IsCancelled()) {
        done.push_back(std::move(*it));
        it = polls_.erase(it);
      } else {
        ++it;
      }
    }
  }
  for (Poll& p : done) p.reactor->Finish(grpc::Status::OK);  // no episode within wait_s
}

}  // namespace gnbench
