// The Workers service without Slurm: gnbench-worker processes started by hand with a worker
// token run a server's job (--workers 0) to the local pool's report, byte for byte; a lease
// that is not renewed expires, its episode runs again and its late result is dropped; users'
// and workers' tokens stay apart; a worker with other maps refuses. (tests/slurm runs the same
// workers as Slurm jobs.)
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <thread>

#include "proto/gnbench.grpc.pb.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

namespace fs = std::filesystem;

constexpr char kUser[] = "alice-token-0001";
constexpr char kWorker[] = "rig-token-000002";

struct Files {
  testing::TempDir tmp;
  fs::path users = tmp.path() / "users", workers = tmp.path() / "workers",
           token = tmp.path() / "token", user_token = tmp.path() / "user-token";
  Files() {
    std::ofstream(users) << "alice " << kUser << "\n";
    std::ofstream(workers) << "rig " << kWorker << "\n";
    std::ofstream(token) << kWorker << "\n";
    std::ofstream(user_token) << kUser << "\n";
  }
};

template <typename Service>
std::unique_ptr<typename Service::Stub> Connect(const std::string& address) {
  return Service::NewStub(grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
}

void Bearer(grpc::ClientContext* ctx, const std::string& token) {
  ctx->AddMetadata("authorization", "Bearer " + token);
}

proto::JobSpec DemoJob() {
  proto::JobSpec spec;
  spec.add_areas("demo");
  spec.set_agent("expert");
  spec.mutable_tasks()->mutable_random()->set_count(30);
  spec.set_seed(11);
  return spec;
}

std::string SubmitJob(const std::string& address, const std::string& token) {
  auto stub = Connect<proto::Benchmark>(address);
  grpc::ClientContext ctx;
  Bearer(&ctx, token);
  proto::SubmitRequest q;
  *q.mutable_spec() = DemoJob();
  proto::SubmitResponse r;
  const grpc::Status s = stub->Submit(&ctx, q, &r);
  EXPECT_TRUE(s.ok()) << s.error_message();
  return r.job().id();
}

// Waits for the job's end and returns its report's JSON ("" when it did not finish).
std::string ReportOf(const std::string& address, const std::string& job) {
  auto stub = Connect<proto::Benchmark>(address);
  for (int i = 0; i < 1200; ++i) {
    grpc::ClientContext ctx;
    proto::ReportRequest q;
    q.set_job(job);
    proto::JobReport r;
    if (stub->GetReport(&ctx, q, &r).ok()) return r.json();
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return "";
}

std::unique_ptr<testing::ChildProcess> StartWorker(const std::string& address,
                                                   const fs::path& token_file,
                                                   const std::vector<std::string>& more = {}) {
  std::vector<std::string> args = {"--server",          address,     "--token-file",
                                   token_file.string(), "--retry-s", "5"};
  args.insert(args.end(), more.begin(), more.end());
  return std::make_unique<testing::ChildProcess>((testing::BinaryDir() / "gnbench-worker").string(),
                                                 args);
}

TEST(Workers, HandStartedWorkersRunAJobToTheLocalPoolsReport) {
  Files f;
  testing::RunningServer local = testing::StartServer({"--workers", "2"});
  ASSERT_FALSE(local.address.empty());
  const std::string expected = ReportOf(local.address, SubmitJob(local.address, ""));
  ASSERT_NE(expected.find("\"episodes\": 30"), std::string::npos) << expected.substr(0, 300);

  testing::RunningServer server =
      testing::StartServer({"--workers", "0", "--tokens", f.users.string(), "--worker-tokens",
                            f.workers.string(), "--lease-s", "1"});
  ASSERT_FALSE(server.address.empty());
  auto workers = Connect<proto::Workers>(server.address);
  {  // No work yet: an empty lease after the wait.
    grpc::ClientContext ctx;
    Bearer(&ctx, kWorker);
    proto::LeaseRequest q;
    q.set_wait_s(0.1);
    proto::EpisodeLease lease;
    ASSERT_TRUE(workers->Lease(&ctx, q, &lease).ok());
    EXPECT_TRUE(lease.lease().empty());
  }
  const std::string job = SubmitJob(server.address, kUser);
  // A worker that takes an episode and never returns (a stalled node).
  proto::EpisodeLease stalled;
  {
    grpc::ClientContext ctx;
    Bearer(&ctx, kWorker);
    proto::LeaseRequest q;
    q.set_wait_s(5);
    q.set_worker("stalled test worker");
    ASSERT_TRUE(workers->Lease(&ctx, q, &stalled).ok());
    ASSERT_FALSE(stalled.lease().empty());
    EXPECT_EQ(stalled.job(), job);
    EXPECT_EQ(stalled.index(), 0);
    EXPECT_EQ(stalled.area(), "demo");
    EXPECT_EQ(stalled.area_digest().size(), 64u);
    EXPECT_NE(stalled.task_json().find("\"start_node\""), std::string::npos);
    EXPECT_DOUBLE_EQ(stalled.lease_s(), 1.0);
  }
  {  // The job shows where its episode runs.
    auto bench = Connect<proto::Benchmark>(server.address);
    grpc::ClientContext ctx;
    proto::ListJobsRequest q;
    proto::ListJobsResponse r;
    ASSERT_TRUE(bench->ListJobs(&ctx, q, &r).ok());
    ASSERT_GE(r.jobs_size(), 1);
    ASSERT_EQ(r.jobs(0).running_size(), 1);
    EXPECT_EQ(r.jobs(0).running(0).index(), 0);
    EXPECT_EQ(r.jobs(0).running(0).where(), "stalled test worker");
  }
  auto w1 = StartWorker(server.address, f.token, {"--name", "rig one"});
  auto w2 = StartWorker(server.address, f.token);
  const std::string got = ReportOf(server.address, job);
  EXPECT_EQ(got, expected) << "the workers' report differs from the local pool's";
  {  // The stalled lease expired: its renewal and its late result are refused, nothing stored.
    grpc::ClientContext rctx;
    Bearer(&rctx, kWorker);
    proto::RenewRequest rq;
    rq.set_lease(stalled.lease());
    proto::RenewResponse rr;
    EXPECT_EQ(workers->Renew(&rctx, rq, &rr).error_code(), grpc::StatusCode::NOT_FOUND);
    grpc::ClientContext ctx;
    Bearer(&ctx, kWorker);
    proto::CompleteRequest q;
    q.set_lease(stalled.lease());
    q.mutable_result()->set_index(0);
    q.mutable_result()->set_outcome("success");
    proto::CompleteResponse r;
    const grpc::Status s = workers->Complete(&ctx, q, &r);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::ABORTED);
    EXPECT_NE(s.error_message().find("the result is dropped"), std::string::npos);
  }
  EXPECT_EQ(ReportOf(server.address, job), expected);
}

TEST(Workers, TokensStayApart) {
  Files f;
  testing::RunningServer server = testing::StartServer(
      {"--workers", "1", "--tokens", f.users.string(), "--worker-tokens", f.workers.string()});
  ASSERT_FALSE(server.address.empty());
  auto workers = Connect<proto::Workers>(server.address);
  auto lease_with = [&](const std::string& token) {
    grpc::ClientContext ctx;
    if (!token.empty()) Bearer(&ctx, token);
    proto::LeaseRequest q;
    proto::EpisodeLease lease;
    return workers->Lease(&ctx, q, &lease);
  };
  grpc::Status s = lease_with(kUser);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(s.error_message(), "authorization: a user's token (--tokens) cannot lease episodes");
  EXPECT_EQ(lease_with("").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(lease_with("some-other-token").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_TRUE(lease_with(kWorker).ok());
  {  // wait_s is bounded
    grpc::ClientContext ctx;
    Bearer(&ctx, kWorker);
    proto::LeaseRequest q;
    q.set_wait_s(31);
    proto::EpisodeLease lease;
    s = workers->Lease(&ctx, q, &lease);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_EQ(s.error_message(), "lease: wait_s: must be 0 to 30 seconds");
  }
  {  // A worker token cannot submit.
    auto bench = Connect<proto::Benchmark>(server.address);
    grpc::ClientContext ctx;
    Bearer(&ctx, kWorker);
    proto::SubmitRequest q;
    *q.mutable_spec() = DemoJob();
    proto::SubmitResponse r;
    s = bench->Submit(&ctx, q, &r);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::PERMISSION_DENIED);
    EXPECT_EQ(s.error_message(),
              "authorization: a worker token (--worker-tokens) can only lease episodes");
  }
  // gnbench-worker with a user's token: exit 2, the refusal on one line.
  auto w = StartWorker(server.address, f.user_token);
  EXPECT_EQ(w->Wait(), 2);
}

TEST(Workers, AServerThatCannotRunItsEpisodesDoesNotStart) {
  Files f;
  auto r = testing::RunCommand((testing::BinaryDir() / "gnbench-server").string() +
                               " --port 0 --workers 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--workers 0 runs no episode here: give --executor slurm or "
                          "--worker-tokens"),
            std::string::npos)
      << r.output;
  std::ofstream(f.tmp.path() / "shared") << "rig " << kUser << "\n";
  r = testing::RunCommand((testing::BinaryDir() / "gnbench-server").string() +
                          " --port 0 --tokens " + f.users.string() + " --worker-tokens " +
                          (f.tmp.path() / "shared").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--worker-tokens: the token of rig is also a user's token in --tokens"),
            std::string::npos)
      << r.output;
}

// A worker that cannot reach its server retries for --retry-s, then exits 3 saying so.
TEST(Workers, AnUnreachableServerEndsTheWorkerAfterItsRetries) {
  Files f;
  testing::RunningServer server =
      testing::StartServer({"--workers", "1", "--worker-tokens", f.workers.string()});
  ASSERT_FALSE(server.address.empty());
  const std::string address = server.address;
  server.process->Kill(SIGKILL);
  server.process->Wait();
  const auto r =
      testing::RunCommand((testing::BinaryDir() / "gnbench-worker").string() + " --server " +
                          address + " --token-file " + f.token.string() + " --retry-s 1");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("the server " + address + " cannot be reached for 1 s"),
            std::string::npos)
      << r.output;
}

// A worker whose copy of an area differs from the server's refuses the episode (it goes back
// to the queue) and exits 2, naming the area; the job then runs on a right worker.
TEST(Workers, AWorkerWithOtherMapsRefuses) {
  Files f;
  const fs::path other = f.tmp.path() / "maps";
  fs::create_directories(other);
  for (const auto& e : fs::directory_iterator(testing::SourceDir() / "maps" / "demo"))
    fs::copy_file(e.path(), other / e.path().filename());
  std::ofstream(other / "demo.yaml", std::ios::app) << "# edited\n";
  testing::RunningServer server = testing::StartServer(
      {"--workers", "0", "--worker-tokens", f.workers.string(), "--lease-s", "5"});
  ASSERT_FALSE(server.address.empty());
  const std::string job = SubmitJob(server.address, "");
  auto bad = StartWorker(server.address, f.token, {"--maps", other.string()});
  EXPECT_EQ(bad->Wait(), 2);
  auto good = StartWorker(server.address, f.token);
  EXPECT_NE(ReportOf(server.address, job).find("\"episodes\": 30"), std::string::npos);
}

}  // namespace
}  // namespace gnbench
