// The Leaderboard service's handlers, in process, over the real parts below them: the shipped
// suites, the demo area, a job engine on an in-memory SQLite store with no worker threads (so a
// submission stays queued), and the submissions. leaderboard_test runs the same calls through a
// server process, to their standings.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>

#include "server/agents/builtin.h"
#include "server/jobs/area_registry.h"
#include "server/jobs/job_manager.h"
#include "server/jobs/job_store.h"
#include "server/leaderboard/submissions.h"
#include "server/leaderboard/suite.h"
#include "server/service/leaderboard_service.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

namespace fs = std::filesystem;

Caller Anonymous() { return {std::nullopt, "ipv4:127.0.0.1:5555"}; }
Caller Bearer(const std::string& token) { return {"Bearer " + token, "ipv4:127.0.0.1:5555"}; }

class LeaderboardHandlersTest : public ::testing::Test {
 protected:
  LeaderboardHandlersTest() {
    tokens.Add("alice", "tok-alice");
    board.weights_dir = weights.path().string();
    submissions = std::make_unique<Submissions>(
        LoadSuites((testing::SourceDir() / "maps" / "suites").string()), areas, agents, jobs, store,
        [this](const std::string& n) { return tokens.HasName(n); }, limits, board);
    service = std::make_unique<LeaderboardService>(context, *submissions);
  }
  const AreaRegistry areas{{fs::path(testing::DemoYaml()).parent_path().string()}};
  const AgentRegistry agents = BuiltinAgents((testing::SourceDir() / "models/compact").string());
  JobStore store{":memory:"};
  ServerLimits limits;
  testing::TempDir weights;
  JobManager jobs{areas,
                  agents,
                  store,
                  limits,
                  /*workers=*/0,
                  [](const std::string&) {},
                  weights.path().string()};
  TokenTable tokens;
  LeaderboardOptions board;
  std::unique_ptr<Submissions> submissions;
  const ServiceContext context{areas, jobs, tokens, limits, false, nullptr};
  std::unique_ptr<LeaderboardService> service;

  proto::SubmitEntryRequest Entry(const std::string& split) {
    proto::SubmitEntryRequest r;
    r.set_suite("demo-v1");
    r.set_split(split);
    r.set_agent("gtl");
    r.mutable_entry()->set_name("my GTL");
    return r;
  }
};

TEST_F(LeaderboardHandlersTest, SuitesAreListedWithWhatTheyNeed) {
  proto::ListSuitesResponse suites;
  ASSERT_TRUE(service->ListSuites(nullptr, nullptr, &suites).ok());
  ASSERT_GE(suites.suites_size(), 3);
  bool demo_val = false, graphnav_unavailable = false;
  for (const proto::Suite& s : suites.suites()) {
    for (const proto::SuiteSplit& split : s.splits()) {
      if (s.name() == "demo-v1" && split.name() == "val") demo_val = split.available();
      if (s.name() == "graphnav-v1") graphnav_unavailable |= !split.available();
    }
  }
  EXPECT_TRUE(demo_val);
  EXPECT_TRUE(graphnav_unavailable);  // only the demo area is hosted here
}

TEST_F(LeaderboardHandlersTest, ASubmissionNeedsACallerAndAKnownSplitAndIsThenQueued) {
  proto::SubmitEntryResponse resp;
  EXPECT_EQ(service->Submit(Anonymous(), Entry("val"), &resp).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(service->Submit(Bearer("tok-alice"), Entry("nope"), &resp).error_code(),
            grpc::StatusCode::NOT_FOUND);
  ASSERT_TRUE(service->Submit(Bearer("tok-alice"), Entry("val"), &resp).ok());
  const proto::JobInfo& job = resp.submission().job();
  EXPECT_EQ(job.owner(), "alice");
  EXPECT_EQ(job.suite(), "demo-v1");
  EXPECT_EQ(job.entry().name(), "my GTL");
  EXPECT_EQ(job.state(), proto::JOB_QUEUED);  // no worker runs it here

  proto::GetSubmissionRequest get;
  get.set_id(job.id());
  proto::GetSubmissionResponse got;
  ASSERT_TRUE(service->GetSubmission(nullptr, &get, &got).ok());
  EXPECT_EQ(got.submission().job().id(), job.id());
  get.set_id("job-999999-none");
  EXPECT_EQ(service->GetSubmission(nullptr, &get, &got).error_code(), grpc::StatusCode::NOT_FOUND);

  proto::ListSubmissionsRequest list;
  list.set_suite("demo-v1");
  proto::ListSubmissionsResponse listed;
  ASSERT_TRUE(service->ListSubmissions(nullptr, &list, &listed).ok());
  ASSERT_EQ(listed.submissions_size(), 1);
  list.set_owner("mallory");
  EXPECT_EQ(service->ListSubmissions(nullptr, &list, &listed).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);  // not a token's name

  proto::StandingsRequest st;
  st.set_suite("demo-v1");
  st.set_split("val");
  proto::StandingsResponse standings;
  ASSERT_TRUE(service->Standings(nullptr, &st, &standings).ok());
  EXPECT_EQ(standings.rows_size(), 0);  // a queued submission does not rank
  EXPECT_FALSE(standings.digest().empty());
}

TEST_F(LeaderboardHandlersTest, AnUploadNeedsACallerAndFiles) {
  proto::WeightSet set;
  auto none = [](proto::WeightChunk*) { return false; };
  EXPECT_EQ(service->UploadWeights(Anonymous(), none, &set).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  const grpc::Status empty = service->UploadWeights(Bearer("tok-alice"), none, &set);
  EXPECT_EQ(empty.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << empty.error_message();
  EXPECT_TRUE(fs::is_empty(weights.path()));  // nothing stored
}

}  // namespace
}  // namespace gnbench
