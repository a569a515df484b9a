// The RemoteAgent.Run handler, in process: an in-process stream stands for the gRPC call and a
// fake of the job engine's interface (tests/service/fake_job_engine.h) for the engine; the
// episodes run in the real executor on the real demo area. The same over a real server:
// remote_agent_test.
#include "server/service/handlers/remote_run_handler.h"

#include <gtest/gtest.h>

#include <condition_variable>
#include <deque>
#include <filesystem>
#include <thread>

#include "server/eval/executor.h"
#include "tests/service/fake_job_engine.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Both ends of one call: the handler reads and writes through AgentStream, the test's client
// through Send, CloseClient and Next.
class PipeStream : public AgentStream {
 public:
  bool Read(proto::AgentMessage* m) override {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait(lock, [&] { return cancelled_ || client_closed_ || !to_server_.empty(); });
    if (cancelled_ || to_server_.empty()) return false;
    *m = to_server_.front();
    to_server_.pop_front();
    return true;
  }
  bool Write(const proto::ServerMessage& m) override {
    std::lock_guard<std::mutex> lock(mu_);
    if (cancelled_ || client_gone_) return false;
    to_client_.push_back(m);
    cv_.notify_all();
    return true;
  }
  void Cancel() override {
    std::lock_guard<std::mutex> lock(mu_);
    cancelled_ = true;
    cv_.notify_all();
  }
  void Send(const proto::AgentMessage& m) {
    std::lock_guard<std::mutex> lock(mu_);
    to_server_.push_back(m);
    cv_.notify_all();
  }
  void CloseClient() {  // the client's side done: no more messages, none read
    std::lock_guard<std::mutex> lock(mu_);
    client_closed_ = client_gone_ = true;
    cv_.notify_all();
  }
  // The server's next message within `wait`; false when none came.
  bool Next(proto::ServerMessage* m, std::chrono::milliseconds wait = std::chrono::seconds(1)) {
    std::unique_lock<std::mutex> lock(mu_);
    if (!cv_.wait_for(lock, wait, [&] { return !to_client_.empty(); })) return false;
    *m = to_client_.front();
    to_client_.pop_front();
    return true;
  }
  bool cancelled() {
    std::lock_guard<std::mutex> lock(mu_);
    return cancelled_;
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<proto::AgentMessage> to_server_;
  std::deque<proto::ServerMessage> to_client_;
  bool cancelled_ = false, client_closed_ = false, client_gone_ = false;
};

proto::AgentMessage Start(int tasks, int width = 32, int height = 24) {
  proto::AgentMessage m;
  proto::RemoteStart* s = m.mutable_start();
  s->mutable_spec()->add_areas("demo");
  s->mutable_spec()->set_agent("mine");
  s->mutable_spec()->set_seed(7);
  s->mutable_spec()->set_max_steps(40);
  s->mutable_spec()->mutable_tasks()->mutable_random()->set_count(tasks);
  s->set_width(width);
  s->set_height(height);
  s->set_step_timeout_ms(2000);
  return m;
}

// The command the test's client sends at each step, and the same as a local agent.
constexpr double kV = 0.3, kW = 0.2;

class ConstantAgent : public Agent {
 public:
  std::string name() const override { return "mine"; }
  AgentNeeds needs() const override { return {}; }
  void Reset(const EpisodeContext&) override {}
  Action Act(const Observation&) override { return {kV, kW}; }
};

// What the client saw: every server message, in order; it answers `answer` observations, then
// closes its side (at once when `answer` is 0, after 'finished' when it is negative).
std::vector<proto::ServerMessage> Client(PipeStream& stream, int answer) {
  std::vector<proto::ServerMessage> seen;
  proto::ServerMessage m;
  while (stream.Next(&m)) {
    seen.push_back(m);
    if (m.has_finished()) break;
    if (!m.has_observation()) continue;
    if (answer == 0) break;
    --answer;
    proto::AgentMessage a;
    a.mutable_action()->set_episode(m.observation().episode());
    a.mutable_action()->set_step(m.observation().step());
    a.mutable_action()->set_v(kV);
    a.mutable_action()->set_w(kW);
    stream.Send(a);
  }
  stream.CloseClient();
  return seen;
}

Caller Anonymous() { return {std::nullopt, "ipv4:127.0.0.1:5555"}; }

class RemoteRunHandlerTest : public ::testing::Test {
 protected:
  const std::string demo_dir = fs::path(testing::DemoYaml()).parent_path().string();
  const AreaRegistry public_areas{{demo_dir}};
  const AreaRegistry hidden_areas{{}, {demo_dir}};
  testing::FakeJobEngine engine;
  ServerLimits limits;
  TokenTable open;
  ServiceContext Context(bool hidden = false) {
    engine.areas = hidden ? &hidden_areas : &public_areas;
    return ServiceContext{*engine.areas, engine, open, limits, false, nullptr};
  }
  // Runs the handler on its own thread against `client`; the handler's status.
  grpc::Status Run(const ServiceContext& ctx, PipeStream& stream,
                   const std::function<void()>& client) {
    grpc::Status status;
    std::thread server([&] { status = HandleRemoteRun(ctx, Anonymous(), stream); });
    client();
    server.join();
    return status;
  }
};

TEST_F(RemoteRunHandlerTest, TheClientsActionsDriveTheExecutorsEpisodes) {
  const ServiceContext ctx = Context();
  PipeStream stream;
  stream.Send(Start(2));
  std::vector<proto::ServerMessage> seen;
  const grpc::Status s = Run(ctx, stream, [&] { seen = Client(stream, 1 << 30); });
  ASSERT_TRUE(s.ok()) << s.error_message();
  const std::vector<std::string> calls = engine.calls;
  ASSERT_GE(seen.size(), 4u);
  EXPECT_TRUE(seen.front().has_started());
  EXPECT_EQ(seen.front().started().spec().seed(), 7u);
  EXPECT_TRUE(seen.back().has_finished());
  // The same tasks, seeds and commands through the executor directly: the same records.
  std::shared_ptr<Job> job;
  ASSERT_TRUE(engine.CreateRemote("x", "x", Start(2).start().spec(), &job, nullptr).ok());
  EpisodeExecutor executor;
  ConstantAgent agent;
  const AreaTasks& at = job->expanded.areas.at(0);
  const AreaScene where{at.area, public_areas.Scene("demo")};
  std::vector<proto::EpisodeResult> results;
  for (const proto::ServerMessage& m : seen) {
    if (m.has_observation()) {
      EXPECT_EQ(m.observation().depth().width(), 32);
      EXPECT_EQ(m.observation().depth().height(), 24);
    }
    if (m.has_result()) results.push_back(m.result());
  }
  ASSERT_EQ(results.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const NavTask& task = at.tasks.at(i);
    const EpisodeRecord rec =
        executor.Run(where, task, agent, EpisodeSeed(7, task.id), job->expanded.episode);
    EXPECT_EQ(results[i].task_id(), task.id);
    EXPECT_EQ(results[i].outcome(), OutcomeName(rec.outcome));
    EXPECT_EQ(results[i].reason(), rec.reason);
    EXPECT_EQ(results[i].steps(), static_cast<int>(rec.steps));
    EXPECT_EQ(results[i].trace_size(), 0) << "no trace goes to the client";
  }
  const std::vector<std::string> stored = {"FinishRemoteEpisode 0 " + results[0].outcome(),
                                           "FinishRemoteEpisode 1 " + results[1].outcome()};
  EXPECT_EQ(calls,
            (std::vector<std::string>{"AcquireRemoteSlot peer ipv4:127.0.0.1",
                                      "CreateRemote anonymous peer ipv4:127.0.0.1", stored[0],
                                      stored[1], "ReleaseRemoteSlot peer ipv4:127.0.0.1"}));
  EXPECT_EQ(seen.back().finished().done(), 2);
  EXPECT_FALSE(stream.cancelled());
}

TEST_F(RemoteRunHandlerTest, ABadStartIsRefusedNamingItsField) {
  const ServiceContext ctx = Context();
  struct Case {
    proto::AgentMessage first;
    grpc::StatusCode code;
    std::string message;
  };
  proto::AgentMessage action;
  action.mutable_action()->set_v(1);
  proto::AgentMessage wide = Start(1, 5000, 24);
  proto::AgentMessage slow = Start(1);
  slow.mutable_start()->set_step_timeout_ms(120000);
  proto::AgentMessage suite = Start(1);
  suite.mutable_start()->set_suite("demo-v1");
  proto::AgentMessage nowhere = Start(1);
  nowhere.mutable_start()->mutable_spec()->set_areas(0, "atlantis");
  const std::vector<Case> cases = {
      {action, grpc::StatusCode::INVALID_ARGUMENT, "start: the first message must be 'start'"},
      {wide, grpc::StatusCode::INVALID_ARGUMENT, "start.width: must be 1..1024, got 5000"},
      {slow, grpc::StatusCode::INVALID_ARGUMENT,
       "start.step_timeout_ms: must be 1..60000, got 120000"},
      {suite, grpc::StatusCode::NOT_FOUND, "suite: this server has no suites"},
      {nowhere, grpc::StatusCode::INVALID_ARGUMENT, "areas[0]: unknown area 'atlantis'"},
  };
  for (const Case& c : cases) {
    engine.calls.clear();
    PipeStream stream;
    stream.Send(c.first);
    const grpc::Status s = Run(ctx, stream, [] {});
    EXPECT_EQ(s.error_code(), c.code) << c.message;
    EXPECT_EQ(s.error_message(), c.message);
    EXPECT_EQ(engine.calls.back(), "ReleaseRemoteSlot peer ipv4:127.0.0.1") << "the slot is freed";
    proto::ServerMessage m;
    EXPECT_FALSE(stream.Next(&m, std::chrono::milliseconds(0))) << "nothing was written";
  }
}

TEST_F(RemoteRunHandlerTest, NoStartInTimeIsCutWithItsReasonWrittenFirst) {
  limits.remote_start_timeout_ms = 100;
  const ServiceContext ctx = Context();
  PipeStream stream;
  const grpc::Status s = Run(ctx, stream, [] {});
  EXPECT_EQ(s.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_EQ(s.error_message(), "start: no 'start' message within 100 ms of the stream's opening");
  proto::ServerMessage m;
  ASSERT_TRUE(stream.Next(&m));
  EXPECT_EQ(m.error(), s.error_message());
  EXPECT_TRUE(stream.cancelled());
  // A client that closes before any message is not waited for.
  PipeStream closed;
  closed.CloseClient();
  const grpc::Status c = Run(ctx, closed, [] {});
  EXPECT_EQ(c.error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_EQ(c.error_message(), "the client closed the stream before 'start'");
}

TEST_F(RemoteRunHandlerTest, AClientGoneMidEpisodeCancelsTheJob) {
  const ServiceContext ctx = Context();
  PipeStream stream;
  stream.Send(Start(2));
  std::vector<proto::ServerMessage> seen;
  const grpc::Status s = Run(ctx, stream, [&] { seen = Client(stream, 3); });
  EXPECT_EQ(s.error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_EQ(s.error_message(), "job job-000002-fake: client disconnected");
  EXPECT_NE(std::find(engine.calls.begin(), engine.calls.end(),
                      "EndRemote JOB_CANCELLED client disconnected"),
            engine.calls.end());
  for (const std::string& c : engine.calls)
    EXPECT_EQ(c.rfind("FinishRemoteEpisode", 0), std::string::npos) << "no episode was stored";
}

TEST_F(RemoteRunHandlerTest, AHiddenAreasJobIsRedactedAndATokenIsNeededWhereTheyAreSet) {
  const ServiceContext ctx = Context(/*hidden=*/true);
  engine.allow_hidden = true;  // as for a leaderboard submission of the hidden split
  PipeStream stream;
  stream.Send(Start(1));
  std::vector<proto::ServerMessage> seen;
  ASSERT_TRUE(Run(ctx, stream, [&] { seen = Client(stream, 1 << 30); }).ok());
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.front().started().spec().seed(), 0u) << "the seed that drew the tasks";
  EXPECT_EQ(seen.back().finished().spec().seed(), 0u);
  // With tokens, an anonymous call reaches no slot.
  TokenTable tokens;
  tokens.Add("alice", "tok-alice");
  const ServiceContext closed{public_areas, engine, tokens, limits, false, nullptr};
  engine.calls.clear();
  PipeStream anonymous;
  anonymous.Send(Start(1));
  EXPECT_EQ(Run(closed, anonymous, [] {}).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_TRUE(engine.calls.empty());
  // A refused slot ends the call before any job.
  engine.slot_refusal = {grpc::StatusCode::RESOURCE_EXHAUSTED, "remote runs: 2 running"};
  PipeStream busy;
  busy.Send(Start(1));
  const grpc::Status b = Run(Context(), busy, [] {});
  EXPECT_EQ(b.error_message(), "remote runs: 2 running");
  EXPECT_EQ(engine.calls, std::vector<std::string>{"AcquireRemoteSlot peer ipv4:127.0.0.1"});
}

}  // namespace
}  // namespace gnbench
