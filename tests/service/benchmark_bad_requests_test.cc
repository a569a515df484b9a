// The Benchmark service's refusals over loopback: each bad request gets its status and a message
// naming the field, and the server stays healthy.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "proto/gnbench.grpc.pb.h"
#include "tests/service/benchmark_support.h"
#include "tests/support/jobs_client.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

using namespace benchmark_testing;
using testing::RandomSpec;
using testing::Stub;
using testing::Submit;

struct BadCase {
  std::string what;
  std::function<void(proto::JobSpec&)> edit;
  grpc::StatusCode code;
  std::string message;
};

// Each field's bad values: the edit of a good spec, the status and the message expected (a table
// of data).
std::vector<BadCase> BadSpecCases() {
  const double nan = std::nan("");
  return {
      {"no areas", [](proto::JobSpec& s) { s.clear_areas(); }, grpc::StatusCode::INVALID_ARGUMENT,
       "areas: empty"},
      {"unknown area", [](proto::JobSpec& s) { s.set_areas(0, "area_99"); },
       grpc::StatusCode::INVALID_ARGUMENT, "areas[0]: unknown area 'area_99'"},
      {"area twice", [](proto::JobSpec& s) { s.add_areas("demo"); },
       grpc::StatusCode::INVALID_ARGUMENT, "areas[1]: area 'demo' named twice"},
      {"unknown agent", [](proto::JobSpec& s) { s.set_agent("oracle"); },
       grpc::StatusCode::INVALID_ARGUMENT, "agent: unknown agent 'oracle'"},
      {"no tasks", [](proto::JobSpec& s) { s.clear_tasks(); }, grpc::StatusCode::INVALID_ARGUMENT,
       "tasks: empty"},
      {"negative count",
       [](proto::JobSpec& s) { s.mutable_tasks()->mutable_random()->set_count(-3); },
       grpc::StatusCode::INVALID_ARGUMENT, "tasks.random.count: must be at least 1, got -3"},
      {"over the task limit",
       [](proto::JobSpec& s) { s.mutable_tasks()->mutable_random()->set_count(51); },
       grpc::StatusCode::RESOURCE_EXHAUSTED,
       "tasks.random.count: 51 tasks, the limit per job is 50"},
      {"bad difficulty",
       [](proto::JobSpec& s) { s.mutable_tasks()->mutable_random()->set_difficulty("IV"); },
       grpc::StatusCode::INVALID_ARGUMENT, "tasks.random.difficulty: 'IV' is not I, II or III"},
      {"bad starts",
       [](proto::JobSpec& s) { s.mutable_tasks()->mutable_random()->set_starts("door"); },
       grpc::StatusCode::INVALID_ARGUMENT, "tasks.random.starts: 'door' is not node or room"},
      {"negative max_steps", [](proto::JobSpec& s) { s.set_max_steps(-1); },
       grpc::StatusCode::INVALID_ARGUMENT, "max_steps: negative"},
      {"unknown protocol",
       [](proto::JobSpec& s) { s.set_protocol(static_cast<proto::Protocol>(9)); },
       grpc::StatusCode::INVALID_ARGUMENT, "protocol: unknown value"},
      {"empty list", [](proto::JobSpec& s) { s.mutable_tasks()->mutable_list(); },
       grpc::StatusCode::INVALID_ARGUMENT, "tasks.list.tasks: empty"},
      {"unknown node",
       [](proto::JobSpec& s) {
         auto* t = s.mutable_tasks()->mutable_list()->add_tasks();
         t->mutable_start()->set_x(2.5);
         t->set_start_node("office_1");
         t->set_goal_node("office_77");
       },
       grpc::StatusCode::INVALID_ARGUMENT,
       "tasks.list.tasks[0].goal_node: unknown node 'office_77' in demo"},
      {"NaN start",
       [nan](proto::JobSpec& s) {
         auto* t = s.mutable_tasks()->mutable_list()->add_tasks();
         t->mutable_start()->set_y(nan);
         t->set_start_node("office_1");
         t->set_goal_node("WC_1");
       },
       grpc::StatusCode::INVALID_ARGUMENT, "tasks.list.tasks[0].start.y: not a finite number"},
      {"plan off the map's edges",
       [](proto::JobSpec& s) {
         auto* t = s.mutable_tasks()->mutable_list()->add_tasks();
         t->mutable_start()->set_x(2.5);
         t->set_start_node("office_1");
         t->set_goal_node("WC_1");
         t->add_plan("office_1");
         t->add_plan("WC_1");
       },
       grpc::StatusCode::INVALID_ARGUMENT,
       "tasks.list.tasks[0]: task 0: plan has no edge office_1 -> WC_1"},
  };
}

// Unknown jobs, a report before the job is done, and the limit of concurrent jobs per owner.
void CheckJobRefusals(const std::string& address) {
  for (const char* cmd : {"watch job-000777", "report job-000777", "cancel job-000777"}) {
    int rc = -1;
    const std::string out = Gnbench(address, cmd, &rc);
    EXPECT_EQ(rc, 2) << cmd;
    EXPECT_NE(out.find("NOT_FOUND: job: unknown job 'job-000777'"), std::string::npos)
        << cmd << ": " << out;
  }
  proto::JobInfo first, second, third;
  ASSERT_TRUE(Submit(address, RandomSpec("demo", 50, 1), &first).ok());
  {
    grpc::ClientContext ctx;
    proto::ReportRequest q;
    q.set_job(first.id());
    proto::JobReport r;
    const grpc::Status s = Stub(address)->GetReport(&ctx, q, &r);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << s.error_message();
  }
  // Concurrent jobs per owner: without tokens, per peer address.
  ASSERT_TRUE(Submit(address, RandomSpec("demo", 50, 2), &second).ok());
  const grpc::Status over = Submit(address, RandomSpec("demo", 5, 3), &third);
  EXPECT_EQ(over.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(over.error_message().find(
                "jobs: peer ipv4:127.0.0.1 already has 2 queued or running jobs, the limit is 2"),
            std::string::npos)
      << over.error_message();
}

// Image resolution over the limit, client flags the client itself refuses, and no path from a
// request.
void CheckClientRefusals(const std::string& address) {
  int rc = -1;
  std::string out =
      Gnbench(address, "render demo --pose 2.5,7,0 --width 800 --height 600 -o /dev/null", &rc);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(out.find("INVALID_ARGUMENT: width: 800 is over the server's limit of 640"),
            std::string::npos)
      << out;
  out = Gnbench(address, "submit --area demo --tasks random:x", &rc);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(out.find("--tasks: random:N needs a count, got 'random:x'"), std::string::npos) << out;
  out = Gnbench(address, "submit --area demo --tasks authors --random-starts room", &rc);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(out.find("--random-starts: applies to --tasks random:N only"), std::string::npos)
      << out;
  // Nothing a client sends is used as a path: an area named like a file is just unknown.
  out = Gnbench(address, "submit --area ../../etc/passwd", &rc);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(out.find("areas[0]: unknown area '../../etc/passwd'"), std::string::npos) << out;
  // The server is still healthy after all of it.
  out = Gnbench(address, "jobs", &rc);
  EXPECT_EQ(rc, 0) << out;
}

TEST(Benchmark, BadRequestsGetTheirStatusAndAMessageNamingTheField) {
  testing::RunningServer server =
      testing::StartServer({"--workers", "1", "--max-tasks-per-job", "50", "--max-jobs-per-owner",
                            "2", "--max-image-side", "640", "--max-message-bytes", "65536"});
  ASSERT_FALSE(server.address.empty());
  for (const BadCase& c : BadSpecCases()) {
    proto::JobSpec spec = RandomSpec("demo", 5, 1);
    c.edit(spec);
    proto::JobInfo job;
    const grpc::Status s = Submit(server.address, spec, &job);
    EXPECT_EQ(s.error_code(), c.code) << c.what << ": " << s.error_message();
    EXPECT_NE(s.error_message().find(c.message), std::string::npos)
        << c.what << ": " << s.error_message();
  }
  // A request over --max-message-bytes is refused by gRPC itself.
  {
    proto::JobSpec spec = RandomSpec("demo", 5, 1);
    spec.set_agent(std::string(70000, 'x'));
    proto::JobInfo job;
    EXPECT_EQ(Submit(server.address, spec, &job).error_code(),
              grpc::StatusCode::RESOURCE_EXHAUSTED);
  }
  ASSERT_NO_FATAL_FAILURE(CheckJobRefusals(server.address));
  CheckClientRefusals(server.address);
}

TEST(Benchmark, UnreachableServerExitsThree) {
  int rc = -1;
  const std::string out = Gnbench("127.0.0.1:1", "jobs", &rc);
  EXPECT_EQ(rc, 3) << out;
  EXPECT_NE(out.find("UNAVAILABLE"), std::string::npos) << out;
}

}  // namespace
}  // namespace gnbench
