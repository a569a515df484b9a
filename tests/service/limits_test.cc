// Bounded resources per client, on a real gnbench-server: remote-run streams are capped (for the
// server and per owner) from their first byte and cut when no 'start' comes in time, and without
// tokens the job quota is per peer address, not one "anonymous" quota for everyone.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "proto/gnbench.grpc.pb.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

namespace fs = std::filesystem;
using Stream = grpc::ClientReaderWriter<proto::AgentMessage, proto::ServerMessage>;

// A RemoteAgent.Run stream that sends nothing: its context and stream.
struct IdleRun {
  IdleRun(const std::string& address, const std::string& token = "") {
    stub = proto::RemoteAgent::NewStub(
        grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
    if (!token.empty()) ctx.AddMetadata("authorization", "Bearer " + token);
    stream = stub->Run(&ctx);
  }
  // Reads to the end; the status the server ended the stream with, and in `error` the reason
  // it gave before cutting it.
  grpc::Status End(std::string* error = nullptr) {
    proto::ServerMessage m;
    while (stream->Read(&m)) {
      if (m.has_error() && error) *error = m.error();
    }
    return stream->Finish();
  }
  std::unique_ptr<proto::RemoteAgent::Stub> stub;
  grpc::ClientContext ctx;
  std::unique_ptr<Stream> stream;
};

proto::AgentMessage Start(int count) {
  proto::AgentMessage m;
  auto* s = m.mutable_start();
  s->mutable_spec()->add_areas("demo");
  s->mutable_spec()->set_agent("limits-test");
  s->mutable_spec()->set_max_steps(2);
  s->mutable_spec()->mutable_tasks()->mutable_random()->set_count(count);
  s->set_width(16);
  s->set_height(12);
  return m;
}

TEST(Limits, RemoteRunsAreCappedFromTheirFirstByteAndCutWithoutAStart) {
  testing::RunningServer server =
      testing::StartServer({"--workers", "1", "--max-remote-runs", "3", "--remote-start-timeout-s",
                            "1.5", "--max-remote-runs-per-owner", "3"});
  ASSERT_FALSE(server.address.empty());
  const int threads_before = testing::ProcStatus(server.process->pid(), "Threads");
  std::vector<std::unique_ptr<IdleRun>> idle;
  for (int i = 0; i < 3; ++i) idle.push_back(std::make_unique<IdleRun>(server.address));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the three hold their slots
  // 50 more streams that never start: each refused at once, none holds a thread.
  for (int i = 0; i < 50; ++i) {
    IdleRun extra(server.address);
    const grpc::Status s = extra.End();
    EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
    if (i == 0) {
      EXPECT_EQ(s.error_message(),
                "remote runs: 3 starting or running, the server's limit is 3 (--max-remote-runs)");
    }
  }
  const int threads_during = testing::ProcStatus(server.process->pid(), "Threads");
  EXPECT_LT(threads_during - threads_before, 20)
      << threads_before << " threads before, " << threads_during << " with 53 streams opened";
  // The three that never sent 'start' are cut at the deadline.
  for (auto& run : idle) {
    std::string why;
    const grpc::Status s = run->End(&why);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::CANCELLED) << s.error_message();
    EXPECT_EQ(why, "start: no 'start' message within 1500 ms of the stream's opening");
  }
  // Their slots are free again: a real run goes through.
  IdleRun run(server.address);
  ASSERT_TRUE(run.stream->Write(Start(1)));
  proto::ServerMessage m;
  ASSERT_TRUE(run.stream->Read(&m));
  EXPECT_TRUE(m.has_started());
  run.ctx.TryCancel();
}

TEST(Limits, RemoteRunsAreCappedPerOwner) {
  testing::TempDir tmp;
  const fs::path tokens = tmp.path() / "tokens";
  std::ofstream(tokens) << "alice alice-secret-1\nbob bob-secret-22\n";
  testing::RunningServer server =
      testing::StartServer({"--workers", "1", "--tokens", tokens.string(),
                            "--max-remote-runs-per-owner", "2", "--remote-start-timeout-s", "2"});
  ASSERT_FALSE(server.address.empty());
  IdleRun a1(server.address, "alice-secret-1"), a2(server.address, "alice-secret-1");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  IdleRun a3(server.address, "alice-secret-1");
  const grpc::Status s = a3.End();
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
  EXPECT_EQ(s.error_message(),
            "remote runs: alice has 2 starting or running, the limit is 2 "
            "(--max-remote-runs-per-owner)");
  IdleRun b(server.address, "bob-secret-22");
  ASSERT_TRUE(b.stream->Write(Start(1)));
  proto::ServerMessage m;
  ASSERT_TRUE(b.stream->Read(&m));
  EXPECT_TRUE(m.has_started()) << "bob is not held back by alice's runs";
  b.ctx.TryCancel();
}

grpc::Status SubmitLong(const std::string& address) {
  auto stub =
      proto::Benchmark::NewStub(grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  grpc::ClientContext ctx;
  proto::SubmitRequest q;
  q.mutable_spec()->add_areas("demo");
  q.mutable_spec()->set_agent("expert");
  q.mutable_spec()->mutable_tasks()->mutable_random()->set_count(500);
  proto::SubmitResponse r;
  return stub->Submit(&ctx, q, &r);
}

// Two peers of one machine: over IPv4 and over IPv6 loopback.
TEST(Limits, WithoutTokensTheJobQuotaIsPerPeerAddress) {
  testing::RunningServer server =
      testing::StartServer({"--workers", "1", "--host", "[::]", "--max-jobs-per-owner", "1"});
  ASSERT_FALSE(server.address.empty());
  const std::string port = server.address.substr(server.address.rfind(':') + 1);
  const std::string v4 = "127.0.0.1:" + port, v6 = "[::1]:" + port;
  ASSERT_TRUE(SubmitLong(v4).ok());
  const grpc::Status again = SubmitLong(v4);
  EXPECT_EQ(again.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << again.error_message();
  EXPECT_EQ(again.error_message().rfind("jobs: peer ipv", 0), 0u) << again.error_message();
  const grpc::Status other = SubmitLong(v6);
  EXPECT_TRUE(other.ok()) << "one peer filled the quota of another: " << other.error_message();
}

// A submitted-then-cancelled 10,000-task job once left 11 MB behind, and a restart reloaded every
// job (232 MB against 74 MB fresh). Ended jobs now live in the store and are read when asked for.
TEST(Limits, MemoryDoesNotGrowWithTheJobsHistory) {
  testing::TempDir tmp;
  const fs::path db = tmp.path() / "jobs.db";
  long fresh = 0;
  {
    testing::RunningServer clean = testing::StartServer({"--workers", "1"});
    fresh = testing::ProcStatus(clean.process->pid(), "VmRSS");
  }
  testing::RunningServer server = testing::StartServer({"--workers", "1", "--db", db.string()});
  ASSERT_FALSE(server.address.empty());
  auto stub = proto::Benchmark::NewStub(
      grpc::CreateChannel(server.address, grpc::InsecureChannelCredentials()));
  std::string last;
  long warm = 0;
  for (int i = 0; i < 40; ++i) {
    if (i == 10) warm = testing::ProcStatus(server.process->pid(), "VmRSS");
    grpc::ClientContext c1, c2;
    proto::SubmitRequest q;
    q.mutable_spec()->add_areas("demo");
    q.mutable_spec()->set_agent("expert");
    q.mutable_spec()->set_seed(i);
    q.mutable_spec()->mutable_tasks()->mutable_random()->set_count(10000);
    proto::SubmitResponse r;
    ASSERT_TRUE(stub->Submit(&c1, q, &r).ok());
    proto::CancelRequest cq;
    cq.set_job(r.job().id());
    proto::CancelResponse cr;
    ASSERT_TRUE(stub->Cancel(&c2, cq, &cr).ok());
    last = r.job().id();
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the heap is trimmed each second
  const long end = testing::ProcStatus(server.process->pid(), "VmRSS");
  EXPECT_LT(end - warm, 50 * 1024)
      << "RSS " << warm << " kB after 10 cancelled 10,000-task jobs, " << end << " kB after 40";
  // Ended jobs are still there when asked for.
  grpc::ClientContext c3;
  proto::ListJobsRequest lq;
  proto::ListJobsResponse lr;
  ASSERT_TRUE(stub->ListJobs(&c3, lq, &lr).ok());
  ASSERT_EQ(lr.jobs_size(), 40);
  EXPECT_EQ(lr.jobs(0).id(), last);
  EXPECT_EQ(lr.jobs(0).state(), proto::JOB_CANCELLED);
  // A restart does not load the history.
  server.process->Kill(SIGTERM);
  EXPECT_EQ(server.process->Wait(), 0);
  testing::RunningServer again = testing::StartServer({"--workers", "1", "--db", db.string()});
  const long restarted = testing::ProcStatus(again.process->pid(), "VmRSS");
  EXPECT_LT(restarted - fresh, 30 * 1024)
      << "RSS " << fresh << " kB fresh, " << restarted << " kB restarted on 40 ended jobs";
}

// A 1 MB name once came back whole in the error, and the client saw "RESOURCE_EXHAUSTED: received
// initial metadata size exceeds limit" instead of the real INVALID_ARGUMENT.
TEST(Limits, AHugeNameGetsItsOwnErrorQuotedShort) {
  testing::RunningServer server = testing::StartServer({"--workers", "1"});
  ASSERT_FALSE(server.address.empty());
  auto stub = proto::Benchmark::NewStub(
      grpc::CreateChannel(server.address, grpc::InsecureChannelCredentials()));
  for (const char* field : {"agent", "area"}) {
    grpc::ClientContext ctx;
    proto::SubmitRequest q;
    q.mutable_spec()->add_areas(std::string(field) == "area" ? std::string(1 << 20, 'a') : "demo");
    q.mutable_spec()->set_agent(std::string(field) == "agent" ? std::string(1 << 20, 'x')
                                                              : "expert");
    q.mutable_spec()->mutable_tasks()->mutable_random()->set_count(1);
    proto::SubmitResponse r;
    const grpc::Status s = stub->Submit(&ctx, q, &r);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT)
        << field << ": " << s.error_message().substr(0, 200);
    EXPECT_LT(s.error_message().size(), 300u) << field;
    EXPECT_NE(s.error_message().find("... (1048576 bytes)"), std::string::npos)
        << s.error_message().substr(0, 300);
  }
}

}  // namespace
}  // namespace gnbench
