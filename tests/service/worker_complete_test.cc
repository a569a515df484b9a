// Workers.Complete stores only the leased episode's record from the worker token holding the
// lease: another worker's completion or renewal is PERMISSION_DENIED and leaves the lease; a
// record of another area, task or index, an unknown outcome, a plan completion out of [0, 1] or
// NaN, steps out of the step limit are INVALID_ARGUMENT naming the field, and the episode runs
// again; the report at the end holds only episodes that ran. (On b11bda3 every one was stored.)
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <thread>

#include "proto/gnbench.grpc.pb.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

namespace fs = std::filesystem;

class WorkerComplete : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ofstream(tmp.path() / "users") << "alice alice-token-0001\n";
    std::ofstream(tmp.path() / "workers") << "w1 w1-token-000001\nw2 w2-token-000002\n";
    std::ofstream(tmp.path() / "w1") << "w1-token-000001\n";
    server = testing::StartServer({"--workers", "0", "--tokens", (tmp.path() / "users").string(),
                                   "--worker-tokens", (tmp.path() / "workers").string()});
    ASSERT_FALSE(server.address.empty());
    auto channel = grpc::CreateChannel(server.address, grpc::InsecureChannelCredentials());
    workers = proto::Workers::NewStub(channel);
    bench = proto::Benchmark::NewStub(channel);
    grpc::ClientContext ctx;
    ctx.AddMetadata("authorization", "Bearer alice-token-0001");
    proto::SubmitRequest q;
    q.mutable_spec()->add_areas("demo");
    q.mutable_spec()->set_agent("expert");
    q.mutable_spec()->mutable_tasks()->mutable_random()->set_count(2);
    q.mutable_spec()->set_seed(5);
    proto::SubmitResponse r;
    ASSERT_TRUE(bench->Submit(&ctx, q, &r).ok());
    job = r.job().id();
  }

  proto::EpisodeLease Lease(const std::string& token) {
    grpc::ClientContext ctx;
    ctx.AddMetadata("authorization", "Bearer " + token);
    proto::LeaseRequest q;
    q.set_wait_s(5);
    proto::EpisodeLease lease;
    EXPECT_TRUE(workers->Lease(&ctx, q, &lease).ok());
    return lease;
  }
  grpc::Status Complete(const std::string& token, const std::string& lease,
                        const proto::EpisodeResult& result) {
    grpc::ClientContext ctx;
    ctx.AddMetadata("authorization", "Bearer " + token);
    proto::CompleteRequest q;
    q.set_lease(lease);
    *q.mutable_result() = result;
    proto::CompleteResponse r;
    return workers->Complete(&ctx, q, &r);
  }
  grpc::Status Renew(const std::string& token, const std::string& lease) {
    grpc::ClientContext ctx;
    ctx.AddMetadata("authorization", "Bearer " + token);
    proto::RenewRequest q;
    q.set_lease(lease);
    proto::RenewResponse r;
    return workers->Renew(&ctx, q, &r);
  }
  // A made-up success for the leased episode, in range.
  static proto::EpisodeResult Fabricated(const proto::EpisodeLease& lease) {
    proto::EpisodeResult r;
    r.set_index(lease.index());
    r.set_area(lease.area());
    std::smatch m;
    const std::string& tasks = lease.task_json();
    EXPECT_TRUE(std::regex_search(tasks, m, std::regex("\"id\": *([0-9]+)")));
    r.set_task_id(std::stoi(m[1]));
    r.set_agent("expert");
    r.set_outcome("success");
    r.set_difficulty("I");
    r.set_plan_completion(1.0);
    r.set_steps(10);
    return r;
  }

  testing::TempDir tmp;
  testing::RunningServer server;
  std::unique_ptr<proto::Workers::Stub> workers;
  std::unique_ptr<proto::Benchmark::Stub> bench;
  std::string job;
};

TEST_F(WorkerComplete, OnlyTheHolderCompletesOrRenews) {
  const proto::EpisodeLease lease = Lease("w1-token-000001");
  ASSERT_FALSE(lease.lease().empty());
  const grpc::Status s = Complete("w2-token-000002", lease.lease(), Fabricated(lease));
  EXPECT_EQ(s.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(s.error_message(),
            "complete: lease '" + lease.lease() + "' is held by another worker token");
  EXPECT_EQ(Renew("w2-token-000002", lease.lease()).error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_TRUE(Renew("w1-token-000001", lease.lease()).ok()) << "the lease stays its holder's";
  EXPECT_TRUE(Complete("w1-token-000001", lease.lease(), Fabricated(lease)).ok());
}

TEST_F(WorkerComplete, ARecordNotOfTheLeasedEpisodeOrOutOfRangeRunsAgain) {
  struct Case {
    std::function<void(proto::EpisodeResult*)> edit;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[](proto::EpisodeResult* r) { r->set_area("area_1"); },
       "result.area: 'area_1', not the leased episode's 'demo'"},
      {[](proto::EpisodeResult* r) { r->set_task_id(999); },
       "result.task_id: 999, not the leased episode's"},
      {[](proto::EpisodeResult* r) { r->set_index(r->index() + 1); }, "result.index: "},
      {[](proto::EpisodeResult* r) { r->set_outcome("triumph"); },
       "result.outcome: 'triumph' is not an outcome"},
      {[](proto::EpisodeResult* r) { r->set_plan_completion(7.5); },
       "result.plan_completion: 7.5 is not in [0, 1]"},
      {[](proto::EpisodeResult* r) { r->set_plan_completion(std::nan("")); },
       "result.plan_completion: NaN is not in [0, 1]"},
      {[](proto::EpisodeResult* r) { r->set_steps(-5); }, "result.steps: -5 is not in [0, "},
      {[](proto::EpisodeResult* r) { r->set_steps(100000); },
       "result.steps: 100000 is not in [0, "},
  };
  for (const Case& c : cases) {
    const proto::EpisodeLease lease = Lease("w1-token-000001");
    ASSERT_FALSE(lease.lease().empty()) << "the episode was not put back: " << c.message;
    proto::EpisodeResult r = Fabricated(lease);
    c.edit(&r);
    const grpc::Status s = Complete("w1-token-000001", lease.lease(), r);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << c.message;
    EXPECT_EQ(s.error_message().rfind("complete: " + c.message, 0), 0u) << s.error_message();
  }
  // The episodes run for real: a worker finishes the job; only its two records are stored.
  testing::ChildProcess w(
      (testing::BinaryDir() / "gnbench-worker").string(),
      {"--server", server.address, "--token-file", (tmp.path() / "w1").string(), "--retry-s", "5"});
  std::string report;
  for (int i = 0; i < 600 && report.empty(); ++i) {
    grpc::ClientContext ctx;
    proto::ReportRequest q;
    q.set_job(job);
    proto::JobReport r;
    if (bench->GetReport(&ctx, q, &r).ok()) report = r.json();
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_NE(report.find("\"episodes\": 2"), std::string::npos) << report.substr(0, 400);
  std::smatch pc;  // the summary's plan completion: a number (a stored NaN reads null)
  EXPECT_TRUE(std::regex_search(report, pc,
                                std::regex("\"summary\": \\{[^}]*\"plan_completion\": ([^,}]+)")));
  EXPECT_NE(pc.size() > 1 ? pc[1].str() : "", "null");
  EXPECT_EQ(report.find("area_1"), std::string::npos);
}

}  // namespace
}  // namespace gnbench
