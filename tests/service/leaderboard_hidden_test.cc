// Hidden areas (two copies of the demo bundle under other names, one with the authors' tasks and
// one without) leak nothing metric, and their daily limits hold.
#include "tests/service/leaderboard_fixture.h"

namespace gnbench {
namespace {

using namespace leaderboard_testing;
namespace fs = std::filesystem;
using grpc::StatusCode;

// The hidden areas through the Areas service: listed not, their topological map without a
// coordinate, no picture, no depth.
void CheckHiddenAreaReads(Board& b) {
  auto areas = proto::Areas::NewStub(b.channel);
  {
    grpc::ClientContext ctx;
    proto::ListAreasResponse r;
    ASSERT_TRUE(areas->ListAreas(&ctx, {}, &r).ok());
    ASSERT_EQ(r.areas_size(), 1);
    EXPECT_EQ(r.areas(0).name(), "demo");
  }
  proto::GetAreaResponse demo;
  {
    grpc::ClientContext ctx;
    proto::GetAreaRequest q;
    q.set_name("demo");
    ASSERT_TRUE(areas->GetArea(&ctx, q, &demo).ok());
  }
  {  // The topological map a GraphNav agent is given, and no coordinate, size or polygon.
    grpc::ClientContext ctx;
    proto::GetAreaRequest q;
    q.set_name("vault");
    proto::GetAreaResponse r;
    ASSERT_TRUE(areas->GetArea(&ctx, q, &r).ok());
    const proto::AreaInfo& a = r.area();
    EXPECT_EQ(a.name(), "vault");
    EXPECT_EQ(a.resolution(), 0);
    EXPECT_EQ(a.rows(), 0);
    EXPECT_EQ(a.width_m(), 0);
    EXPECT_EQ(a.rooms_size(), 0);
    ASSERT_EQ(a.topo_map().nodes_size(), demo.area().topo_map().nodes_size());
    ASSERT_EQ(a.topo_map().edges_size(), demo.area().topo_map().edges_size());
    for (int i = 0; i < a.topo_map().nodes_size(); ++i) {
      const proto::Node& n = a.topo_map().nodes(i);
      EXPECT_EQ(n.name(), demo.area().topo_map().nodes(i).name());
      EXPECT_EQ(n.kind(), demo.area().topo_map().nodes(i).kind());
      EXPECT_EQ(n.x(), 0);
      EXPECT_EQ(n.y(), 0);
    }
    for (int i = 0; i < a.topo_map().edges_size(); ++i) {
      const proto::Edge& e = a.topo_map().edges(i);
      EXPECT_EQ(e.behavior(), demo.area().topo_map().edges(i).behavior());
      EXPECT_EQ(e.heading(), 0);
      EXPECT_EQ(e.length(), 0);
    }
    EXPECT_EQ(r.map_png(), "");
  }
  {
    grpc::ClientContext ctx;
    proto::GetAreaRequest q;
    q.set_name("vault");
    q.set_include_map_png(true);
    proto::GetAreaResponse r;
    const grpc::Status s = areas->GetArea(&ctx, q, &r);
    EXPECT_EQ(s.error_code(), StatusCode::PERMISSION_DENIED);
    EXPECT_EQ(s.error_message(), "include_map_png: 'vault' is a hidden area: no map picture");
  }
  {
    grpc::ClientContext ctx;
    proto::RenderDepthRequest q;
    q.set_area("annex");
    q.mutable_pose()->set_x(3);
    q.mutable_pose()->set_y(3);
    proto::DepthImage r;
    const grpc::Status s = areas->RenderDepth(&ctx, q, &r);
    EXPECT_EQ(s.error_code(), StatusCode::PERMISSION_DENIED);
    EXPECT_EQ(s.error_message(), "area: 'annex' is a hidden area: no depth is rendered of it");
  }
}

// A job on a hidden area outside a suite: refused, by Submit and by a remote run.
void CheckOutsideASuiteRefused(Board& b) {
  {
    grpc::ClientContext ctx;
    b.Prepare(ctx, "alice-token-1");
    proto::SubmitRequest q;
    q.mutable_spec()->add_areas("demo");
    q.mutable_spec()->add_areas("vault");
    q.mutable_spec()->set_agent("expert");
    q.mutable_spec()->mutable_tasks()->mutable_random()->set_count(2);
    proto::SubmitResponse r;
    const grpc::Status s = proto::Benchmark::NewStub(b.channel)->Submit(&ctx, q, &r);
    EXPECT_EQ(s.error_code(), StatusCode::PERMISSION_DENIED);
    EXPECT_EQ(s.error_message(),
              "areas[1]: 'vault' is a hidden area: it runs only as a leaderboard submission of its "
              "suite");
    grpc::ClientContext rctx;
    b.Prepare(rctx, "alice-token-1");
    auto stream = proto::RemoteAgent::NewStub(b.channel)->Run(&rctx);
    proto::AgentMessage m;
    *m.mutable_start()->mutable_spec() = q.spec();
    m.mutable_start()->mutable_spec()->set_agent("mine");
    ASSERT_TRUE(stream->Write(m));
    stream->WritesDone();
    proto::ServerMessage sm;
    while (stream->Read(&sm)) {
    }
    EXPECT_EQ(stream->Finish().error_code(), StatusCode::PERMISSION_DENIED);
  }
}

// A submission to the hidden split: aggregate figures only, in its watch, report, listing and row.
void CheckHiddenSubmission(Board& b) {
  proto::SubmissionStatus sub;
  ASSERT_TRUE(b.Submit("alice-token-1", "test", "expert", "Alice's expert", &sub).ok());
  EXPECT_EQ(sub.quota(), "1 of 2 left today");
  EXPECT_EQ(sub.job().spec().seed(), 0u) << "the secret's seed is not shown";
  // Watching it, live and replayed once it ended: progress, no episode, and no success count or
  // rate until the last event (once, each event's count told the episode's outcome).
  auto watch = [&](bool ended) {
    grpc::ClientContext ctx;
    proto::WatchRequest q;
    q.set_job(sub.job().id());
    auto reader = proto::Benchmark::NewStub(b.channel)->Watch(&ctx, q);
    proto::JobEvent e;
    std::vector<proto::JobEvent> events;
    while (reader->Read(&e)) events.push_back(e);
    EXPECT_TRUE(reader->Finish().ok());
    EXPECT_GE(events.size(), ended ? 33u : 2u);
    for (const proto::JobEvent& ev : events) {
      EXPECT_FALSE(ev.has_episode());
      EXPECT_EQ(ev.job().spec().seed(), 0u);
      if (ev.job().state() == proto::JOB_QUEUED || ev.job().state() == proto::JOB_RUNNING) {
        EXPECT_EQ(ev.job().successes(), 0) << "at " << ev.job().done() << " done";
        EXPECT_EQ(ev.running_success_rate(), 0) << "at " << ev.job().done() << " done";
      }
    }
    EXPECT_EQ(events.back().job().state(), proto::JOB_DONE);
    return events.back().job().successes();  // the aggregate, at the end
  };
  const int live = watch(false);
  const proto::GetSubmissionResponse g = b.WaitEnd(sub.job().id());
  EXPECT_EQ(watch(true), g.score().success().successes());
  EXPECT_EQ(live, g.score().success().successes());
  ASSERT_EQ(g.submission().job().state(), proto::JOB_DONE);
  EXPECT_EQ(g.score().success().attempts(), 32);
  EXPECT_EQ(g.score().per_area().at("annex").attempts(), 24);
  EXPECT_EQ(g.score().per_area().at("vault").attempts(), 8);
  EXPECT_EQ(g.score().outcomes(), "") << "no per-episode outcome of a hidden split";
  EXPECT_EQ(g.report().json(), "");
  EXPECT_EQ(g.report().csv(), "");
  EXPECT_EQ(g.report().markdown().find("|"), std::string::npos) << g.report().markdown();
  ASSERT_EQ(g.report().areas_size(), 2);
  for (const proto::AreaReport& a : g.report().areas()) {
    EXPECT_EQ(a.json(), "");
    EXPECT_EQ(a.csv(), "");
    EXPECT_EQ(a.markdown(), "");
    EXPECT_GT(a.success().attempts(), 0) << "Table I's cells stay";
  }
  {  // The Benchmark service's report and listing of it are as redacted.
    grpc::ClientContext ctx;
    proto::ReportRequest q;
    q.set_job(sub.job().id());
    proto::JobReport r;
    ASSERT_TRUE(proto::Benchmark::NewStub(b.channel)->GetReport(&ctx, q, &r).ok());
    EXPECT_EQ(r.csv(), "");
    EXPECT_EQ(r.areas(0).json(), "");
    grpc::ClientContext lctx;
    proto::ListJobsResponse l;
    ASSERT_TRUE(proto::Benchmark::NewStub(b.channel)->ListJobs(&lctx, {}, &l).ok());
    for (const auto& j : l.jobs()) EXPECT_EQ(j.spec().seed(), 0u);
  }
  proto::StandingsResponse st;
  ASSERT_TRUE(b.Standings("test", &st).ok());
  ASSERT_EQ(st.rows_size(), 1);
  EXPECT_EQ(st.rows(0).score().outcomes(), "");
  EXPECT_EQ(st.rows(0).job().spec().seed(), 0u);
}

// The daily limit: a second, then RESOURCE_EXHAUSTED saying when the next is allowed; bob has his
// own. A cancelled submission counts, is shown as cancelled and is not ranked.
void CheckDailyLimit(Board& b) {
  proto::SubmissionStatus second, third;
  proto::StandingsResponse st;
  ASSERT_TRUE(b.Submit("alice-token-1", "test", "gtl", "Alice's GTL", &second).ok());
  EXPECT_EQ(second.quota(), "0 of 2 left today");
  {
    grpc::ClientContext ctx;
    b.Prepare(ctx, "alice-token-1");
    proto::CancelRequest q;
    q.set_job(second.job().id());
    proto::CancelResponse r;
    ASSERT_TRUE(proto::Benchmark::NewStub(b.channel)->Cancel(&ctx, q, &r).ok());
    EXPECT_EQ(r.job().spec().seed(), 0u);
  }
  const grpc::Status over = b.Submit("alice-token-1", "test", "expert", "Again", &third);
  EXPECT_EQ(over.error_code(), StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(over.error_message().rfind("daily limit: alice has made 2 of 2 submissions to "
                                       "demo-v1/test in the last 24 hours; the next is allowed at ",
                                       0),
            0u)
      << over.error_message();
  EXPECT_TRUE(b.Submit("alice-token-1", "val", "expert", "Public", &third).ok())
      << "the limit is per split";
  proto::SubmissionStatus bobs;
  EXPECT_TRUE(b.Submit("bob-token-22", "test", "phasenet", "PN", &bobs).ok());
  EXPECT_EQ(bobs.quota(), "1 of 2 left today");
  proto::ListSubmissionsResponse list;
  ASSERT_TRUE(b.List("demo-v1", "test", "alice", &list).ok());
  ASSERT_EQ(list.submissions_size(), 2);
  EXPECT_EQ(list.submissions(0).job().state(), proto::JOB_CANCELLED);
  EXPECT_NE(list.submissions(0).summary().find("(not ranked)"), std::string::npos);
  {  // Only the ones still queued or running: bob's.
    grpc::ClientContext ctx;
    b.Prepare(ctx, "");
    proto::ListSubmissionsRequest q;
    q.set_suite("demo-v1");
    q.set_split("test");
    q.set_active(true);
    proto::ListSubmissionsResponse active;
    ASSERT_TRUE(proto::Leaderboard::NewStub(b.channel)->ListSubmissions(&ctx, q, &active).ok());
    for (const auto& x : active.submissions()) {
      EXPECT_TRUE(x.job().state() == proto::JOB_QUEUED || x.job().state() == proto::JOB_RUNNING);
      EXPECT_EQ(x.job().owner(), "bob");
    }
  }
  b.WaitEnd(bobs.job().id());
  ASSERT_TRUE(b.Standings("test", &st).ok());
  EXPECT_EQ(st.rows_size(), 2) << "the cancelled one is not ranked";
}

// The secret seeds the hidden random tasks: another secret, other tasks, another digest; the same
// secret, the same digest.
void CheckSecretSeedsTheDigest(Board& b, const fs::path& tmp, const fs::path& hidden) {
  const fs::path secret = tmp / "secret";
  std::ofstream(secret) << "operator's secret";
  const std::string base = FindSplit(b.Suites(), "demo-v1", "test")->digest();
  std::string with_secret[2];
  for (int k = 0; k < 2; ++k) {
    testing::RunningServer other =
        testing::StartServer({"--workers", "1", "--hidden-maps", hidden.string(),
                              "--leaderboard-secret", secret.string()});
    ASSERT_FALSE(other.address.empty());
    with_secret[k] = FindSplit(Board(other.address).Suites(), "demo-v1", "test")->digest();
  }
  EXPECT_EQ(with_secret[0], with_secret[1]);
  EXPECT_NE(with_secret[0], base);
}

TEST_F(LeaderboardTest, HiddenAreasLeakNothingMetric) {
  testing::RunningServer server = Start();
  ASSERT_FALSE(server.address.empty());
  Board b(server.address);
  ASSERT_NO_FATAL_FAILURE(CheckHiddenAreaReads(b));
  ASSERT_NO_FATAL_FAILURE(CheckOutsideASuiteRefused(b));
  ASSERT_NO_FATAL_FAILURE(CheckHiddenSubmission(b));
  ASSERT_NO_FATAL_FAILURE(CheckDailyLimit(b));
  CheckSecretSeedsTheDigest(b, tmp_.path(), hidden_);
}

// A suite of procgen splits (public floors 5 and 6, two tasks each; three hidden floors, four
// tasks each; 17 hidden floors, one task each, past the areas a request may name) beside the
// shipped ones, in a folder of its own.

// A hidden bundle that cannot be read: ListSuites says the split is unavailable, not where its
// files are or what is wrong in them (once it showed the path and the parse error to anyone).
TEST_F(LeaderboardTest, AnUnreadableHiddenBundleShowsNoPathOrError) {
  std::ofstream(hidden_ / "annex_tasks.json") << "{\"area\": \"annex\", \"tasks\": [ oops";
  testing::RunningServer server = Start();
  ASSERT_FALSE(server.address.empty());
  Board b(server.address);
  const proto::ListSuitesResponse suites = b.Suites();
  const proto::SuiteSplit* test = FindSplit(suites, "demo-v1", "test");
  ASSERT_NE(test, nullptr);
  EXPECT_FALSE(test->available());
  EXPECT_EQ(test->unavailable(), "its areas could not be read (the server's log has the reason)");
  const proto::SuiteSplit* val = FindSplit(suites, "demo-v1", "val");
  ASSERT_NE(val, nullptr);
  EXPECT_TRUE(val->available()) << "a public split stays open";
}

}  // namespace
}  // namespace gnbench
