// The RemoteAgent service over loopback: a client drives the robot episode by episode; what it
// receives (plans, depth exactly as rendered), what is stored, a stalled agent's "agent timeout"
// while the server keeps answering others, a client that disconnects, and bad starts.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <fstream>
#include <future>
#include <thread>

#include "proto/gnbench.grpc.pb.h"
#include "server/area/bundle.h"
#include "server/eval/task.h"
#include "server/sim/depth_renderer.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

using Clock = std::chrono::steady_clock;

class RemoteAgentTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    server_ = new testing::RunningServer(testing::StartServer({"--workers", "1"}));
    ASSERT_FALSE(server_->address.empty());
  }
  static void TearDownTestSuite() {
    server_->process->Kill(SIGTERM);
    EXPECT_EQ(server_->process->Wait(), 0);
    delete server_;
  }
  static std::shared_ptr<grpc::Channel> Channel() {
    return grpc::CreateChannel(server_->address, grpc::InsecureChannelCredentials());
  }
  static proto::AgentMessage Start(int count, int max_steps, int width = 64, int height = 48,
                                   int timeout_ms = 0) {
    proto::AgentMessage m;
    auto* s = m.mutable_start();
    s->mutable_spec()->add_areas("demo");
    s->mutable_spec()->set_agent("test-agent");
    s->mutable_spec()->set_seed(3);
    s->mutable_spec()->set_max_steps(max_steps);
    s->mutable_spec()->mutable_tasks()->mutable_random()->set_count(count);
    s->set_width(width);
    s->set_height(height);
    s->set_step_timeout_ms(timeout_ms);
    return m;
  }
  static testing::RunningServer* server_;
};
testing::RunningServer* RemoteAgentTest::server_ = nullptr;

// One observation: the depth the server renders (at step 0 the local render of the start pose),
// answered first stale (a wrong step: ignored), then with a turn in place.
void AnswerObservation(
    const proto::RemoteObservation& o, const std::vector<NavTask>& tasks, RayCastRenderer& renderer,
    grpc::ClientReaderWriter<proto::AgentMessage, proto::ServerMessage>& stream) {
  ASSERT_EQ(o.depth().width(), 64);
  ASSERT_EQ(o.depth().height(), 48);
  ASSERT_EQ(o.depth().depth_mm().size(), 64u * 48u * 2u);
  if (o.step() == 0) {  // the robot has not moved: the image is the one rendered at the start pose
    DepthImage local;
    renderer.Render(tasks.at(o.episode()).start, local);
    const Grid<uint16_t> mm = DepthToMillimetres(local);
    const std::string& b = o.depth().depth_mm();
    int same = 0;
    for (size_t i = 0; i < mm.data.size(); ++i) {
      same += (static_cast<uint8_t>(b[2 * i]) | (static_cast<uint8_t>(b[2 * i + 1]) << 8)) ==
              mm.data[i];
    }
    EXPECT_EQ(same, static_cast<int>(mm.data.size()));
  }
  // A stale answer first (wrong step): ignored. Then the real one: turn in place.
  proto::AgentMessage a;
  a.mutable_action()->set_episode(o.episode());
  a.mutable_action()->set_step(o.step() + 100);
  a.mutable_action()->set_v(0.5);
  ASSERT_TRUE(stream.Write(a));
  a.mutable_action()->set_step(o.step());
  a.mutable_action()->set_v(0.0);
  a.mutable_action()->set_w(0.3);
  ASSERT_TRUE(stream.Write(a));
}

TEST_F(RemoteAgentTest, DrivesEpisodesWithTheDepthTheServerRenders) {
  const Area area = LoadArea(testing::DemoYaml());
  const std::vector<NavTask> tasks = RandomTasks(area, 2, 3);
  auto stub = proto::RemoteAgent::NewStub(Channel());
  grpc::ClientContext ctx;
  auto stream = stub->Run(&ctx);
  ASSERT_TRUE(stream->Write(Start(2, 12)));
  proto::ServerMessage m;
  ASSERT_TRUE(stream->Read(&m));
  ASSERT_TRUE(m.has_started());
  const std::string job = m.started().id();
  EXPECT_TRUE(m.started().remote());
  EXPECT_EQ(m.started().total(), 2);
  CameraSpec camera;
  camera.width = 64;
  camera.height = 48;
  const auto scene = CompiledScene::Compile(area);
  RayCastRenderer renderer(scene, camera);
  int episodes = 0, results = 0, observations = 0;
  bool finished = false;
  while (stream->Read(&m)) {
    if (m.has_episode()) {
      const NavTask& t = tasks.at(episodes);
      EXPECT_EQ(m.episode().episode(), episodes);
      EXPECT_EQ(m.episode().task_id(), t.id);
      ASSERT_EQ(m.episode().plan_size(), static_cast<int>(t.plan.size()));
      for (size_t i = 0; i < t.plan.size(); ++i) EXPECT_EQ(m.episode().plan(i).node(), t.plan[i]);
      const ResolvedTask rt = ResolveTask(area, t);
      EXPECT_EQ(static_cast<int>(m.episode().plan(0).behavior()),
                static_cast<int>(rt.plan.behaviors[0]));
      ++episodes;
    } else if (m.has_observation()) {
      ASSERT_NO_FATAL_FAILURE(AnswerObservation(m.observation(), tasks, renderer, *stream));
      ++observations;
    } else if (m.has_result()) {
      EXPECT_EQ(m.result().outcome(), "step limit") << m.result().reason();
      EXPECT_EQ(m.result().steps(), 12);
      EXPECT_EQ(m.result().agent(), "test-agent");
      EXPECT_EQ(m.result().trace_size(), 0);
      // Turning in place at 0.3 rad/s for 12 steps of 0.2 s drives nowhere.
      EXPECT_LT(m.result().path_length(), 0.01);
      ++results;
    } else if (m.has_finished()) {
      finished = true;
      EXPECT_EQ(m.finished().state(), proto::JOB_DONE);
      stream->WritesDone();
    }
  }
  EXPECT_TRUE(stream->Finish().ok());
  EXPECT_TRUE(finished);
  EXPECT_EQ(episodes, 2);
  EXPECT_EQ(results, 2);
  EXPECT_EQ(observations, 24);
  // Stored as a job like any other, with a report.
  auto bench = proto::Benchmark::NewStub(Channel());
  grpc::ClientContext rc;
  proto::ReportRequest q;
  q.set_job(job);
  proto::JobReport r;
  ASSERT_TRUE(bench->GetReport(&rc, q, &r).ok());
  EXPECT_TRUE(r.job().remote());
  ASSERT_EQ(r.areas_size(), 1);
  EXPECT_EQ(r.areas(0).episodes(), 2);
  EXPECT_EQ(r.areas(0).failures().at("step limit"), 2);
  EXPECT_NE(r.markdown().find("# test-agent on demo"), std::string::npos) << r.markdown();
}

TEST_F(RemoteAgentTest, AStalledAgentTimesOutAndTheServerKeepsAnswering) {
  auto stub = proto::RemoteAgent::NewStub(Channel());
  grpc::ClientContext ctx;
  auto stream = stub->Run(&ctx);
  ASSERT_TRUE(stream->Write(Start(1, 50)));  // the default step deadline: 5 s
  proto::ServerMessage m;
  ASSERT_TRUE(stream->Read(&m));
  ASSERT_TRUE(m.has_started());
  const auto t0 = Clock::now();
  // While this agent says nothing, another client is served at once.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  {
    grpc::ClientContext other;
    other.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(2));
    proto::ListAreasResponse areas;
    EXPECT_TRUE(proto::Areas::NewStub(Channel())->ListAreas(&other, {}, &areas).ok());
    EXPECT_GE(areas.areas_size(), 1);
  }
  bool result = false;
  while (stream->Read(&m)) {
    if (m.has_result()) {
      result = true;
      EXPECT_EQ(m.result().outcome(), "agent failure");
      EXPECT_EQ(m.result().reason(), "agent timeout");
      EXPECT_EQ(m.result().steps(), 0);
      const double waited = std::chrono::duration<double>(Clock::now() - t0).count();
      EXPECT_GT(waited, 4.5);
      EXPECT_LT(waited, 9.0);
    }
    if (m.has_finished()) stream->WritesDone();
  }
  EXPECT_TRUE(result);
  EXPECT_TRUE(stream->Finish().ok());
}

TEST_F(RemoteAgentTest, AClientThatDisconnectsEndsItsRunWithoutHarmingOtherJobs) {
  auto bench = proto::Benchmark::NewStub(Channel());
  proto::SubmitResponse other;
  {
    grpc::ClientContext c;
    proto::SubmitRequest q;
    q.mutable_spec()->add_areas("demo");
    q.mutable_spec()->set_agent("expert");
    q.mutable_spec()->mutable_tasks()->mutable_random()->set_count(6);
    ASSERT_TRUE(bench->Submit(&c, q, &other).ok());
  }
  std::string job;
  {
    auto stub = proto::RemoteAgent::NewStub(Channel());
    grpc::ClientContext ctx;
    auto stream = stub->Run(&ctx);
    ASSERT_TRUE(stream->Write(Start(3, 100)));
    proto::ServerMessage m;
    while (stream->Read(&m) && !m.has_observation()) {
      if (m.has_started()) job = m.started().id();
    }
    ctx.TryCancel();  // gone mid-episode
    stream->Finish();
  }
  // The remote run ends cancelled; the other job finishes as usual.
  proto::JobInfo remote, expert;
  for (int i = 0; i < 200; ++i) {
    grpc::ClientContext c;
    proto::ListJobsResponse r;
    ASSERT_TRUE(bench->ListJobs(&c, {}, &r).ok());
    for (const auto& j : r.jobs()) {
      if (j.id() == job) remote = j;
      if (j.id() == other.job().id()) expert = j;
    }
    if (remote.state() == proto::JOB_CANCELLED && expert.state() == proto::JOB_DONE) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(remote.state(), proto::JOB_CANCELLED);
  EXPECT_EQ(remote.error(), "client disconnected");
  EXPECT_EQ(remote.done(), 0);
  EXPECT_EQ(expert.state(), proto::JOB_DONE);
  EXPECT_EQ(expert.done(), 6);
}

// A client that sends every action ahead and never reads once made the server queue every
// observation (1024x1024 images: RSS 72 to 688 MB after 300 steps). With one observation in
// flight the server holds at most one image for it, and the run fails its own episodes.
TEST_F(RemoteAgentTest, AClientThatNeverReadsHoldsOneObservationNotAll) {
  const long before = testing::ProcStatus(server_->process->pid(), "VmRSS");
  auto stub = proto::RemoteAgent::NewStub(Channel());
  grpc::ClientContext ctx;
  auto stream = stub->Run(&ctx);
  ASSERT_TRUE(stream->Write(Start(2, 1000, 1024, 1024, 1500)));
  for (int step = 0; step < 1000; ++step) {
    proto::AgentMessage a;
    a.mutable_action()->set_episode(0);
    a.mutable_action()->set_step(step);
    a.mutable_action()->set_w(0.3);
    ASSERT_TRUE(stream->Write(a));
  }
  std::this_thread::sleep_for(std::chrono::seconds(5));
  const long during = testing::ProcStatus(server_->process->pid(), "VmRSS");
  ctx.TryCancel();
  ASSERT_GT(before, 0);
  EXPECT_LT(during - before, 100 * 1024)
      << "RSS " << before << " kB before, " << during << " kB with the client not reading";
  // The server goes on answering.
  grpc::ClientContext lctx;
  proto::ListJobsRequest lq;
  proto::ListJobsResponse lr;
  EXPECT_TRUE(proto::Benchmark::NewStub(Channel())->ListJobs(&lctx, lq, &lr).ok());
}

TEST_F(RemoteAgentTest, BadStartsAreRefusedNamingTheField) {
  struct Case {
    proto::AgentMessage first;
    std::string message;
  };
  proto::AgentMessage action;
  action.mutable_action()->set_v(1);
  proto::AgentMessage unknown_area = Start(1, 10);
  unknown_area.mutable_start()->mutable_spec()->set_areas(0, "nowhere");
  proto::AgentMessage bad_name = Start(1, 10);
  bad_name.mutable_start()->mutable_spec()->set_agent("rm -rf /");
  const std::vector<Case> cases = {
      {action, "start: the first message must be 'start'"},
      {Start(1, 10, 5000, 48), "start.width: must be 1..1024, got 5000"},
      {Start(1, 10, 64, -2), "start.height: must be 1..1024, got -2"},
      {Start(1, 10, 64, 48, 120000), "start.step_timeout_ms: must be 1..60000, got 120000"},
      {Start(0, 10), "tasks.random.count: must be at least 1, got 0"},
      {Start(1, -5), "max_steps: negative"},
      {unknown_area, "areas[0]: unknown area 'nowhere'"},
      {bad_name, "agent: 'rm -rf /' is not a name"},
  };
  for (const Case& c : cases) {
    auto stub = proto::RemoteAgent::NewStub(Channel());
    grpc::ClientContext ctx;
    auto stream = stub->Run(&ctx);
    stream->Write(c.first);
    stream->WritesDone();
    proto::ServerMessage m;
    EXPECT_FALSE(stream->Read(&m));
    const grpc::Status s = stream->Finish();
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT)
        << c.message << ": " << s.error_message();
    EXPECT_NE(s.error_message().find(c.message), std::string::npos) << s.error_message();
  }
}

}  // namespace
}  // namespace gnbench
