// Idle workers cannot starve users: 1,000 lease polls waiting for work (each on the callback
// API, parked on no thread) while 10 users' calls all succeed within 5 s; a job submitted then
// goes to one poll, the others wait on; the server's threads stay few. (On b11bda3 each waiting
// poll held a server thread: 90 idle workers made every user call RESOURCE_EXHAUSTED.)
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <fstream>
#include <thread>

#include "proto/gnbench.grpc.pb.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

using Clock = std::chrono::system_clock;

TEST(WorkersIdle, AThousandWaitingPollsLeaveUsersTheirCalls) {
  testing::TempDir tmp;
  std::ofstream(tmp.path() / "users") << "alice alice-token-0001\n";
  std::ofstream(tmp.path() / "workers") << "rig rig-token-000002\n";
  testing::RunningServer server =
      testing::StartServer({"--workers", "0", "--tokens", (tmp.path() / "users").string(),
                            "--worker-tokens", (tmp.path() / "workers").string()});
  ASSERT_FALSE(server.address.empty());
  auto workers = proto::Workers::NewStub(
      grpc::CreateChannel(server.address, grpc::InsecureChannelCredentials()));
  constexpr int kPolls = 1000;
  std::vector<std::unique_ptr<grpc::ClientContext>> contexts;
  std::vector<proto::EpisodeLease> leases(kPolls);
  proto::LeaseRequest q;
  q.set_wait_s(20);
  std::mutex mu;
  std::condition_variable cv;
  int answered = 0, leased = 0, failed = 0;
  for (int i = 0; i < kPolls; ++i) {
    contexts.push_back(std::make_unique<grpc::ClientContext>());
    contexts.back()->AddMetadata("authorization", "Bearer rig-token-000002");
    workers->async()->Lease(contexts.back().get(), &q, &leases[i], [&, i](grpc::Status s) {
      std::lock_guard<std::mutex> lock(mu);
      ++answered;
      if (s.ok() && !leases[i].lease().empty()) ++leased;
      if (!s.ok() && s.error_code() != grpc::StatusCode::CANCELLED) ++failed;
      cv.notify_all();
    });
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));
  {
    std::lock_guard<std::mutex> lock(mu);
    EXPECT_EQ(answered, 0) << "the polls wait for work (" << failed << " refused)";
  }
  auto channel = grpc::CreateChannel(server.address, grpc::InsecureChannelCredentials());
  auto areas = proto::Areas::NewStub(channel);
  for (int i = 0; i < 10; ++i) {
    grpc::ClientContext ctx;
    ctx.set_deadline(Clock::now() + std::chrono::seconds(5));
    proto::ListAreasResponse r;
    const grpc::Status s = areas->ListAreas(&ctx, {}, &r);
    EXPECT_TRUE(s.ok()) << "user call " << i << ": " << s.error_message();
  }
  EXPECT_LT(testing::ProcStatus(server.process->pid(), "Threads"), 200)
      << "the waiting polls hold threads";
  {  // A job's episode goes to a waiting poll at once.
    grpc::ClientContext ctx;
    ctx.AddMetadata("authorization", "Bearer alice-token-0001");
    ctx.set_deadline(Clock::now() + std::chrono::seconds(5));
    proto::SubmitRequest sq;
    sq.mutable_spec()->add_areas("demo");
    sq.mutable_spec()->set_agent("expert");
    sq.mutable_spec()->mutable_tasks()->mutable_random()->set_count(1);
    proto::SubmitResponse sr;
    ASSERT_TRUE(proto::Benchmark::NewStub(channel)->Submit(&ctx, sq, &sr).ok());
    std::unique_lock<std::mutex> lock(mu);
    EXPECT_TRUE(cv.wait_for(lock, std::chrono::seconds(5), [&] { return leased == 1; }));
    EXPECT_EQ(answered, 1) << "the other polls wait on";
  }
  for (auto& c : contexts) c->TryCancel();
  std::unique_lock<std::mutex> lock(mu);
  EXPECT_TRUE(cv.wait_for(lock, std::chrono::seconds(10), [&] { return answered == kPolls; }));
  EXPECT_EQ(failed, 0);
}

}  // namespace
}  // namespace gnbench
