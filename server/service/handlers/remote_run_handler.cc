#include "server/service/handlers/remote_run_handler.h"

#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

#include "server/eval/episode.h"
#include "server/service/episode_codec.h"
#include "server/sim/depth_renderer.h"

namespace gnbench {
namespace {

using Stream = grpc::ServerReaderWriter<proto::ServerMessage, proto::AgentMessage>;
using Clock = std::chrono::steady_clock;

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
  bool Wait(int episode, int step, Clock::time_point deadline, proto::RemoteAction* out, std::string* why) {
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
  explicit Outbox(Stream* stream) : stream_(stream), thread_([this] { Loop(); }) {}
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
  // Waits until everything queued was written (true) or the deadline passed.
  bool Drain(Clock::time_point deadline) {
    std::unique_lock<std::mutex> lock(mu_);
    return cv_.wait_until(lock, deadline, [&] { return (queue_.empty() && !writing_) || broken_; }) && !broken_;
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
  Stream* stream_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<proto::ServerMessage> queue_;
  bool stop_ = false, writing_ = false, broken_ = false;
  std::thread thread_;
};

// The Agent the episode runner drives: each observation goes to the client, the answer comes back.
class RemoteAgent final : public Agent {
 public:
  RemoteAgent(std::string name, Mailbox& mailbox, Outbox& outbox, std::chrono::milliseconds timeout)
      : name_(std::move(name)), mailbox_(mailbox), outbox_(outbox), timeout_(timeout) {}
  std::string name() const override { return name_; }
  AgentNeeds needs() const override { return {.depth = true}; }
  void Reset(const EpisodeContext&) override {}
  void SetEpisode(int episode) { episode_ = episode; }
  Action Act(const Observation& obs) override {
    proto::ServerMessage m;
    auto* o = m.mutable_observation();
    o->set_episode(episode_);
    o->set_step(obs.step);
    o->mutable_depth()->set_width(obs.depth->width);
    o->mutable_depth()->set_height(obs.depth->height);
    o->mutable_depth()->set_depth_mm(DepthToMillimetreBytes(*obs.depth));
    o->mutable_depth()->set_clip_m(clip_);
    outbox_.Send(std::move(m));
    proto::RemoteAction a;
    Action out;
    std::string why;
    if (!mailbox_.Wait(episode_, obs.step, Clock::now() + timeout_, &a, &why)) {
      out.failure = why;
      return out;
    }
    out.v = a.v();
    out.w = a.w();
    return out;
  }
  double clip_ = 3.5;

 private:
  std::string name_;
  Mailbox& mailbox_;
  Outbox& outbox_;
  std::chrono::milliseconds timeout_;
  int episode_ = 0;
};

grpc::Status Invalid(const std::string& m) { return {grpc::StatusCode::INVALID_ARGUMENT, m}; }

}  // namespace

grpc::Status HandleRemoteRun(const ServiceContext& ctx, grpc::ServerContext& context, Stream* stream) {
  std::string owner;
  if (grpc::Status s = ctx.tokens.Authenticate(context, &owner); !s.ok()) return s;
  proto::AgentMessage first;
  if (!stream->Read(&first)) return {grpc::StatusCode::CANCELLED, "the client closed the stream before 'start'"};
  if (!first.has_start()) return Invalid("start: the first message must be 'start'");
  const proto::RemoteStart& start = first.start();
  CameraSpec camera;
  if (start.width() != 0) camera.width = start.width();
  if (start.height() != 0) camera.height = start.height();
  if (start.width() < 0 || camera.width > ctx.limits.max_image_side) {
    return Invalid("start.width: must be 1.." + std::to_string(ctx.limits.max_image_side) + ", got " + std::to_string(start.width()));
  }
  if (start.height() < 0 || camera.height > ctx.limits.max_image_side) {
    return Invalid("start.height: must be 1.." + std::to_string(ctx.limits.max_image_side) + ", got " + std::to_string(start.height()));
  }
  int timeout_ms = start.step_timeout_ms() == 0 ? 5000 : start.step_timeout_ms();
  if (timeout_ms < 1 || timeout_ms > ctx.limits.max_step_timeout_ms) {
    return Invalid("start.step_timeout_ms: must be 1.." + std::to_string(ctx.limits.max_step_timeout_ms) + ", got " +
                   std::to_string(start.step_timeout_ms()));
  }
  std::shared_ptr<Job> job;
  if (grpc::Status s = ctx.jobs.CreateRemote(owner, start.spec(), &job); !s.ok()) return s;

  Mailbox mailbox;
  std::thread reader([&] {
    proto::AgentMessage m;
    while (stream->Read(&m)) {
      if (m.has_action()) mailbox.Push(m.action());
    }
    mailbox.Close("client disconnected");
  });
  grpc::Status status = grpc::Status::OK;
  {
    Outbox outbox(stream);
    proto::ServerMessage started;
    *started.mutable_started() = job->info;
    outbox.Send(started);
    RemoteAgent agent(start.spec().agent(), mailbox, outbox, std::chrono::milliseconds(timeout_ms));
    agent.clip_ = camera.clip;
    RunnerOptions options = job->expanded.runner;
    options.camera = camera;
    std::string ended;
    int index = 0;
    for (const AreaTasks& at : job->expanded.areas) {
      EpisodeRunner runner(ctx.areas.Scene(at.area->name), *at.area, options);
      for (const NavTask& task : at.tasks) {
        if (ctx.jobs.IsCancelled(job)) ended = "cancelled";
        if (const std::string c = mailbox.closed(); !c.empty()) ended = c;
        if (!ended.empty()) break;
        proto::ServerMessage em;
        auto* e = em.mutable_episode();
        e->set_episode(index);
        e->set_area(at.area->name);
        e->set_task_id(task.id);
        e->set_start_node(task.start_node);
        e->set_goal_node(task.goal_node);
        const ResolvedTask rt = ResolveTask(*at.area, task);
        for (size_t i = 0; i < task.plan.size(); ++i) {
          auto* ps = e->add_plan();
          ps->set_node(task.plan[i]);
          if (rt.error.empty() && i < rt.plan.behaviors.size()) {
            ps->set_behavior(static_cast<proto::Behavior>(static_cast<int>(rt.plan.behaviors[i])));
          }
        }
        e->set_max_steps(options.max_steps);
        outbox.Send(em);
        agent.SetEpisode(index);
        const EpisodeRecord rec = runner.Run(task, agent, job->info.spec().seed() * 1000003u + static_cast<unsigned>(task.id));
        if (rec.outcome == Outcome::kAgentFailure && rec.reason == "client disconnected") {
          ended = rec.reason;
          break;
        }
        ctx.jobs.FinishRemoteEpisode(job, index, rec);
        proto::ServerMessage rm;
        *rm.mutable_result() = WithoutTrace(EncodeEpisode(rec, index));
        outbox.Send(rm);
        ++index;
      }
      if (!ended.empty()) break;
    }
    const auto grace = Clock::now() + std::chrono::milliseconds(timeout_ms);
    if (ended.empty()) {
      proto::ServerMessage fm;
      *fm.mutable_finished() = ctx.jobs.Snapshot(job).job();
      outbox.Send(fm);
      if (!outbox.Drain(grace)) context.TryCancel();
    } else {
      if (ended != "cancelled") ctx.jobs.EndRemote(job, proto::JOB_CANCELLED, ended);
      status = {grpc::StatusCode::CANCELLED, "job " + job->info.id() + ": " + ended};
      if (!outbox.Drain(grace)) context.TryCancel();
    }
    // The client closes its side after 'finished'; one that does not is cut off.
    std::string why;
    proto::RemoteAction unused;
    if (!mailbox.Wait(-1, -1, grace, &unused, &why) && why == "agent timeout") context.TryCancel();
  }  // the outbox's thread ends here (a cancelled stream's writes return at once)
  reader.join();
  return status;
}

}  // namespace gnbench
