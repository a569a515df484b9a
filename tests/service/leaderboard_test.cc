// The leaderboard on a real server: the demo suite's splits, ranked submissions that survive a
// restart, hidden areas (two copies of the demo bundle under other names, one with the authors'
// tasks and one without) that leak nothing metric, daily limits, a remote agent's submission, and
// bad requests answered naming the field.
#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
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
using grpc::StatusCode;

// A message's bytes with its maps in key order (plain serialization orders maps at random).
std::string Bytes(const google::protobuf::Message& m) {
  std::string out;
  {
    google::protobuf::io::StringOutputStream raw(&out);
    google::protobuf::io::CodedOutputStream coded(&raw);
    coded.SetSerializationDeterministic(true);
    m.SerializeToCodedStream(&coded);
  }
  return out;
}

struct Board {
  std::string address;
  std::shared_ptr<grpc::Channel> channel;
  explicit Board(const std::string& a)
      : address(a), channel(grpc::CreateChannel(a, grpc::InsecureChannelCredentials())) {}
  void Prepare(grpc::ClientContext& ctx, const std::string& token) const {
    if (!token.empty()) ctx.AddMetadata("authorization", "Bearer " + token);
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
  }
  proto::ListSuitesResponse Suites() const {
    grpc::ClientContext ctx;
    Prepare(ctx, "");
    proto::ListSuitesResponse r;
    EXPECT_TRUE(proto::Leaderboard::NewStub(channel)->ListSuites(&ctx, {}, &r).ok());
    return r;
  }
  grpc::Status Submit(const std::string& token, const std::string& split, const std::string& agent,
                      const std::string& name, proto::SubmissionStatus* out,
                      const std::string& suite = "demo-v1", const std::string& url = "") const {
    grpc::ClientContext ctx;
    Prepare(ctx, token);
    proto::SubmitEntryRequest q;
    q.set_suite(suite);
    q.set_split(split);
    q.set_agent(agent);
    q.mutable_entry()->set_name(name);
    q.mutable_entry()->set_url(url);
    proto::SubmitEntryResponse r;
    const grpc::Status s = proto::Leaderboard::NewStub(channel)->Submit(&ctx, q, &r);
    *out = r.submission();
    return s;
  }
  grpc::Status Get(const std::string& id, proto::GetSubmissionResponse* r) const {
    grpc::ClientContext ctx;
    Prepare(ctx, "");
    proto::GetSubmissionRequest q;
    q.set_id(id);
    return proto::Leaderboard::NewStub(channel)->GetSubmission(&ctx, q, r);
  }
  // Polls until the submission has ended.
  proto::GetSubmissionResponse WaitEnd(const std::string& id) const {
    proto::GetSubmissionResponse r;
    for (int i = 0; i < 2400; ++i) {
      r.Clear();
      EXPECT_TRUE(Get(id, &r).ok());
      const proto::JobState s = r.submission().job().state();
      if (s != proto::JOB_QUEUED && s != proto::JOB_RUNNING) return r;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ADD_FAILURE() << id << " did not end";
    return r;
  }
  grpc::Status Standings(const std::string& split, proto::StandingsResponse* r,
                         const std::string& suite = "demo-v1") const {
    grpc::ClientContext ctx;
    Prepare(ctx, "");
    proto::StandingsRequest q;
    q.set_suite(suite);
    q.set_split(split);
    return proto::Leaderboard::NewStub(channel)->Standings(&ctx, q, r);
  }
  grpc::Status List(const std::string& suite, const std::string& split, const std::string& owner,
                    proto::ListSubmissionsResponse* r) const {
    grpc::ClientContext ctx;
    Prepare(ctx, "");
    proto::ListSubmissionsRequest q;
    q.set_suite(suite);
    q.set_split(split);
    q.set_owner(owner);
    return proto::Leaderboard::NewStub(channel)->ListSubmissions(&ctx, q, r);
  }
};

const proto::SuiteSplit* FindSplit(const proto::ListSuitesResponse& r, const std::string& suite,
                                   const std::string& split) {
  for (const auto& s : r.suites()) {
    for (const auto& p : s.splits()) {
      if (s.name() == suite && p.name() == split) return &p;
    }
  }
  return nullptr;
}

// The operator's hidden areas: the demo bundle as "vault" (no task file: secret random tasks) and
// as "annex" (with the demo's authors' tasks).
fs::path MakeHiddenMaps(const fs::path& root) {
  const fs::path dir = root / "hidden";
  fs::create_directories(dir);
  const fs::path demo = fs::path(testing::DemoYaml()).parent_path();
  for (const char* f : {"demo.png", "demo.mat", "demo_graph_v1.json"})
    fs::copy_file(demo / f, dir / f);
  fs::copy_file(demo / "demo.yaml", dir / "vault.yaml");
  fs::copy_file(demo / "demo.yaml", dir / "annex.yaml");
  std::string tasks = testing::ReadFile(demo / "demo_tasks.json");
  const std::string from = "\"area\": \"demo\"";
  EXPECT_NE(tasks.find(from), std::string::npos);
  tasks.replace(tasks.find(from), from.size(), "\"area\": \"annex\"");
  std::ofstream(dir / "annex_tasks.json") << tasks;
  return dir;
}

class LeaderboardTest : public ::testing::Test {
 protected:
  void SetUp() override {
    hidden_ = MakeHiddenMaps(tmp_.path());
    tokens_ = tmp_.path() / "tokens";
    std::ofstream(tokens_) << "alice alice-token-1\nbob bob-token-22\n";
    db_ = tmp_.path() / "jobs.sqlite";
  }
  testing::RunningServer Start(std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {
        "--workers",      "2",    "--tokens",   tokens_.string(),      "--hidden-maps",
        hidden_.string(), "--db", db_.string(), "--daily-submissions", "2"};
    args.insert(args.end(), extra.begin(), extra.end());
    return testing::StartServer(args);
  }
  testing::TempDir tmp_;
  fs::path hidden_, tokens_, db_;
};

TEST_F(LeaderboardTest, RanksTheDemoSuiteAndKeepsItsStandingsOverARestart) {
  testing::RunningServer server = Start();
  ASSERT_FALSE(server.address.empty());
  Board b(server.address);
  const proto::ListSuitesResponse suites = b.Suites();
  const proto::SuiteSplit* val = FindSplit(suites, "demo-v1", "val");
  const proto::SuiteSplit* test = FindSplit(suites, "demo-v1", "test");
  ASSERT_TRUE(val && test);
  EXPECT_TRUE(val->available());
  EXPECT_EQ(val->episodes(), 24);
  EXPECT_EQ(val->digest().size(), 64u);
  EXPECT_EQ(val->daily_submissions(), 0) << "public splits are unlimited by default";
  EXPECT_TRUE(test->hidden());
  EXPECT_EQ(std::vector<std::string>(test->areas().begin(), test->areas().end()),
            (std::vector<std::string>{"annex", "vault"}));
  EXPECT_EQ(test->episodes(), 24 + 8) << "annex's authors' tasks, 8 secret random ones on vault";
  EXPECT_EQ(test->daily_submissions(), 2);
  const proto::SuiteSplit* gn = FindSplit(suites, "graphnav-v1", "val");
  ASSERT_TRUE(gn);
  EXPECT_FALSE(gn->available());
  EXPECT_EQ(gn->unavailable(), "area area_1 is not hosted here (--maps)");

  proto::SubmissionStatus expert, gtl, phasenet;
  ASSERT_TRUE(b.Submit("alice-token-1", "val", "expert", "Expert", &expert).ok());
  ASSERT_TRUE(
      b.Submit("bob-token-22", "val", "gtl", "GTL", &gtl, "demo-v1", "https://example.org/gtl")
          .ok());
  ASSERT_TRUE(b.Submit("alice-token-1", "val", "phasenet", "PhaseNet", &phasenet).ok());
  EXPECT_EQ(expert.job().owner(), "alice");
  EXPECT_EQ(expert.job().digest(), val->digest());
  EXPECT_EQ(expert.job().method(), "builtin");
  EXPECT_EQ(expert.quota(), "unlimited submissions to demo-v1/val");
  EXPECT_NE(phasenet.summary().find("queued"), std::string::npos) << phasenet.summary();
  EXPECT_NE(phasenet.summary().find("in line"), std::string::npos) << phasenet.summary();
  // Where each stands while it runs: a running one says how far it is.
  bool saw_running = false;
  for (int i = 0; i < 600 && !saw_running; ++i) {
    proto::GetSubmissionResponse r;
    ASSERT_TRUE(b.Get(phasenet.job().id(), &r).ok());
    const auto& st = r.submission();
    if (st.job().state() == proto::JOB_RUNNING && st.job().done() > 0) {
      saw_running = true;
      EXPECT_EQ(
          st.summary().rfind("running: " + std::to_string(st.job().done()) + "/24 episodes", 0), 0u)
          << st.summary();
      EXPECT_TRUE(st.has_eta_s() || st.summary().find("ETA once") != std::string::npos);
    }
    if (st.job().state() == proto::JOB_DONE) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(saw_running);
  std::map<std::string, proto::GetSubmissionResponse> done;
  for (const auto* s : {&expert, &gtl, &phasenet}) {
    done[s->job().id()] = b.WaitEnd(s->job().id());
    ASSERT_EQ(done[s->job().id()].submission().job().state(), proto::JOB_DONE);
  }
  EXPECT_EQ(done[expert.job().id()].submission().summary(), "finished: 100.0% success (24/24)");

  proto::StandingsResponse st;
  ASSERT_TRUE(b.Standings("val", &st).ok());
  EXPECT_EQ(st.digest(), val->digest());
  ASSERT_EQ(st.rows_size(), 3);
  EXPECT_EQ(st.rows(0).job().id(), expert.job().id());
  for (int i = 0; i < st.rows_size(); ++i) {
    const proto::StandingRow& row = st.rows(i);
    const proto::GetSubmissionResponse& g = done[row.job().id()];
    // The row's figures are the submission's report's.
    EXPECT_EQ(row.score().success().successes(), g.report().success().successes());
    EXPECT_EQ(row.score().success().attempts(), 24);
    EXPECT_EQ(Bytes(row.score()), Bytes(g.score()));
    const double p = row.score().success().rate();
    EXPECT_LE(row.score().wilson_low(), p);
    EXPECT_GE(row.score().wilson_high(), p);
    if (i > 0) {
      EXPECT_GE(st.rows(i - 1).score().success().rate(), p);
    }
    if (i + 1 < st.rows_size()) {
      // The paired comparison, counted here from the two rows' outcomes.
      const std::string& a = row.score().outcomes();
      const std::string& c = st.rows(i + 1).score().outcomes();
      ASSERT_EQ(a.size(), 24u);
      int only_a = 0, only_c = 0;
      for (size_t k = 0; k < a.size(); ++k) {
        only_a += a[k] == 1 && c[k] != 1;
        only_c += c[k] == 1 && a[k] != 1;
      }
      EXPECT_EQ(row.only_this(), only_a);
      EXPECT_EQ(row.only_next(), only_c);
      EXPECT_EQ(row.better_than_next(), only_a > only_c && row.sign_test_p() < 0.05);
    } else {
      EXPECT_FALSE(row.has_sign_test_p());
    }
  }
  EXPECT_EQ(st.rows(0).score().wilson_low() > 0.86 && st.rows(0).score().wilson_low() < 0.87, true)
      << "24 of 24: Wilson's lower bound is 0.862";
  // The per-area and per-behaviour cells of a public submission, and its pictures' source: the
  // report with its episodes.
  const proto::GetSubmissionResponse& g = done[gtl.job().id()];
  EXPECT_EQ(g.score().per_area().at("demo").attempts(), 24);
  EXPECT_GT(g.score().per_behavior().at("cf").attempts(), 0);
  EXPECT_FALSE(g.report().csv().empty());
  EXPECT_EQ(g.submission().job().entry().url(), "https://example.org/gtl");

  // The CLI: suites, standings as CSV, one submission, and `run --suite` gating CI.
  const std::string cli = (testing::BinaryDir() / "gnbench").string() + " --server " + b.address;
  auto r = testing::RunCommand(cli + " suites");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("demo-v1 v1     val    no            24 " + val->digest().substr(0, 12)),
            std::string::npos)
      << r.output;
  r = testing::RunCommand(cli + " standings demo-v1 --split val --format csv", false);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.output.rfind("rank,name,owner,submission,", 0), 0u) << r.output;
  EXPECT_NE(
      r.output.find("\n1,Expert,alice," + expert.job().id() + ",builtin,expert,1.000000,24,24,"),
      std::string::npos)
      << r.output;
  r = testing::RunCommand(cli + " submission " + gtl.job().id(), false);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("GTL by bob on demo-v1/val (builtin gtl)"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("| demo | "), std::string::npos) << r.output;
  const fs::path junit = tmp_.path() / "junit.xml";
  r = testing::RunCommand("GNBENCH_TOKEN=bob-token-22 " + cli +
                          " run --suite demo-v1 --split val --agent expert --name CI --min-success "
                          "0.95 --junit " +
                          junit.string() + " -o /dev/null");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::string xml = testing::ReadFile(junit);
  size_t cases = 0;
  for (size_t at = xml.find("<testcase"); at != std::string::npos;
       at = xml.find("<testcase", at + 1))
    ++cases;
  EXPECT_EQ(cases, 24u) << xml.substr(0, 400);
  r = testing::RunCommand("GNBENCH_TOKEN=bob-token-22 " + cli +
                          " run --suite demo-v1 --split val --agent phasenet --name CI2 "
                          "--min-success 0.99 -o /dev/null");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  r = testing::RunCommand(cli + " submit --suite demo-v1 --split val --area demo --agent expert");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--area: the suite's split fixes it"), std::string::npos) << r.output;

  // A restart resumes nothing here, and serves the same standings and digests.
  ASSERT_TRUE(b.Standings("val", &st).ok());
  const std::string before = Bytes(st);
  EXPECT_EQ(st.rows_size(), 5);
  server.process->Kill(SIGTERM);
  EXPECT_EQ(server.process->Wait(), 0);
  testing::RunningServer again = Start();
  ASSERT_FALSE(again.address.empty());
  Board b2(again.address);
  EXPECT_EQ(Bytes(b2.Suites()), Bytes(suites)) << "the hidden split's secret is kept in --db";
  proto::StandingsResponse st2;
  ASSERT_TRUE(b2.Standings("val", &st2).ok());
  EXPECT_EQ(Bytes(st2), before);
}

TEST_F(LeaderboardTest, HiddenAreasLeakNothingMetric) {
  testing::RunningServer server = Start();
  ASSERT_FALSE(server.address.empty());
  Board b(server.address);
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
  {  // A job on it outside a suite: refused, by Submit and by a remote run.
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
  // A submission to the hidden split: aggregate figures only.
  proto::SubmissionStatus sub, second, third;
  ASSERT_TRUE(b.Submit("alice-token-1", "test", "expert", "Expert", &sub).ok());
  EXPECT_EQ(sub.quota(), "1 of 2 left today");
  EXPECT_EQ(sub.job().spec().seed(), 0u) << "the secret's seed is not shown";
  {  // Watching it: counts and running success, no episode.
    grpc::ClientContext ctx;
    proto::WatchRequest q;
    q.set_job(sub.job().id());
    auto reader = proto::Benchmark::NewStub(b.channel)->Watch(&ctx, q);
    proto::JobEvent e;
    int events = 0;
    while (reader->Read(&e)) {
      ++events;
      EXPECT_FALSE(e.has_episode());
      EXPECT_EQ(e.job().spec().seed(), 0u);
    }
    EXPECT_TRUE(reader->Finish().ok());
    EXPECT_GE(events, 2);
  }
  const proto::GetSubmissionResponse g = b.WaitEnd(sub.job().id());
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

  // The daily limit: a second, then RESOURCE_EXHAUSTED saying when the next is allowed; bob has
  // his own. A cancelled submission counts, is shown as cancelled and is not ranked.
  ASSERT_TRUE(b.Submit("alice-token-1", "test", "gtl", "GTL", &second).ok());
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

  // The secret seeds the hidden random tasks: another secret, other tasks, another digest; the
  // same secret, the same digest.
  const fs::path secret = tmp_.path() / "secret";
  std::ofstream(secret) << "operator's secret";
  const std::string base = FindSplit(b.Suites(), "demo-v1", "test")->digest();
  std::string with_secret[2];
  for (int k = 0; k < 2; ++k) {
    testing::RunningServer other =
        testing::StartServer({"--workers", "1", "--hidden-maps", hidden_.string(),
                              "--leaderboard-secret", secret.string()});
    ASSERT_FALSE(other.address.empty());
    with_secret[k] = FindSplit(Board(other.address).Suites(), "demo-v1", "test")->digest();
  }
  EXPECT_EQ(with_secret[0], with_secret[1]);
  EXPECT_NE(with_secret[0], base);
}

// A suite of procgen splits (public floors 5 and 6, two tasks each; three hidden floors, four
// tasks each; 17 hidden floors, one task each, past the areas a request may name) beside the
// shipped ones, in a folder of its own.
fs::path ProcgenSuites(const fs::path& root) {
  const fs::path dir = root / "suites";
  fs::create_directories(dir);
  for (const char* f : {"demo-v1.yaml", "procgen-v1.yaml"})
    fs::copy_file(testing::SourceDir() / "maps/suites" / f, dir / f);
  std::ofstream(dir / "pg.yaml")
      << "name: pg\nversion: 1\nsplits:\n"
         "  - {name: val, procgen: {floors: 2, tasks: 2, first_seed: 5}}\n"
         "  - {name: test, hidden: true, procgen: {floors: 3, tasks: 4}}\n"
         "  - {name: wide, hidden: true, procgen: {floors: 17, tasks: 1}}\n";
  return dir;
}

int CountTasks(const fs::path& tasks_json) {
  const std::string t = testing::ReadFile(tasks_json);
  int n = 0;
  for (size_t at = t.find("start_room"); at != std::string::npos; at = t.find("start_room", at + 1))
    ++n;
  return n;
}

TEST_F(LeaderboardTest, ProcgenSplitsRunOnFloorsDrawnFromTheSecret) {
  const fs::path suites = ProcgenSuites(tmp_.path());
  {  // Without --procgen the splits say how to have them.
    testing::RunningServer server = Start({"--suites", suites.string()});
    ASSERT_FALSE(server.address.empty());
    const proto::ListSuitesResponse r = Board(server.address).Suites();
    for (const char* split : {"val", "test"}) {
      const proto::SuiteSplit* p = FindSplit(r, "pg", split);
      ASSERT_TRUE(p);
      EXPECT_FALSE(p->available());
      EXPECT_EQ(p->unavailable(),
                "its floors are generated only by a server started with --procgen");
    }
    const testing::CommandResult listed = testing::RunCommand(
        (testing::BinaryDir() / "gnbench").string() + " --server " + server.address + " suites");
    EXPECT_EQ(listed.exit_code, 0) << listed.output;
    EXPECT_NE(listed.output.find("(none); authors; unavailable: its floors are generated only by "
                                 "a server started with --procgen\n"),
              std::string::npos)
        << listed.output;
    EXPECT_FALSE(fs::exists(db_.string() + ".procgen"));
  }
  // procgen-v1 would write 150 floors: this server reads pg and the demo suite alone.
  fs::remove(suites / "procgen-v1.yaml");
  std::string digest[2];
  proto::SuiteSplit val;
  for (int run = 0; run < 2; ++run) {
    testing::RunningServer server = Start({"--suites", suites.string(), "--procgen"});
    ASSERT_FALSE(server.address.empty());
    Board b(server.address);
    const proto::ListSuitesResponse r = b.Suites();
    const proto::SuiteSplit* test = FindSplit(r, "pg", "test");
    ASSERT_TRUE(test);
    ASSERT_TRUE(test->available()) << test->unavailable();
    val = *FindSplit(r, "pg", "val");
    ASSERT_TRUE(val.available()) << val.unavailable();
    const fs::path folder = db_.string() + ".procgen/pg/test";
    EXPECT_EQ(std::vector<std::string>(test->areas().begin(), test->areas().end()),
              (std::vector<std::string>{"pg_test_001", "pg_test_002", "pg_test_003"}));
    EXPECT_EQ(test->episodes(), 12) << "four tasks on each of three floors";
    int public_tasks = 0;
    for (const char* a : {"floor_5", "floor_6"})
      public_tasks += CountTasks(db_.string() + ".procgen/pg/val/" + a + "_tasks.json");
    EXPECT_EQ(val.episodes(), public_tasks);
    EXPECT_EQ(public_tasks, 4);
    // The operator's suite fixes a split's areas: the limit of areas a request names (16) is not
    // its; it still binds a request.
    const proto::SuiteSplit* wide = FindSplit(r, "pg", "wide");
    ASSERT_TRUE(wide);
    EXPECT_TRUE(wide->available()) << wide->unavailable();
    EXPECT_EQ(wide->areas_size(), 17);
    EXPECT_EQ(wide->episodes(), 17);
    const testing::CommandResult listed = testing::RunCommand(
        (testing::BinaryDir() / "gnbench").string() + " --server " + server.address + " suites");
    EXPECT_NE(listed.output.find(" pg_wide_001,...,pg_wide_017 (17 areas); authors\n"),
              std::string::npos)
        << listed.output;
    {
      grpc::ClientContext ctx;
      proto::SubmitRequest q;
      b.Prepare(ctx, "alice-token-1");
      for (int i = 0; i < 17; ++i) q.mutable_spec()->add_areas("demo");
      q.mutable_spec()->set_agent("expert");
      q.mutable_spec()->mutable_tasks()->set_authors(true);
      proto::SubmitResponse sr;
      const grpc::Status st = proto::Benchmark::NewStub(b.channel)->Submit(&ctx, q, &sr);
      EXPECT_EQ(st.error_code(), StatusCode::RESOURCE_EXHAUSTED);
      EXPECT_EQ(st.error_message(), "areas: 17 areas, the limit is 16");
    }
    digest[run] = test->digest();
    const auto mtime = fs::last_write_time(folder / "pg_test_002.mat");
    // demo-v1's hidden split stays on the --hidden-maps areas.
    const proto::SuiteSplit* demo_test = FindSplit(r, "demo-v1", "test");
    EXPECT_EQ(std::vector<std::string>(demo_test->areas().begin(), demo_test->areas().end()),
              (std::vector<std::string>{"annex", "vault"}));
    auto areas = proto::Areas::NewStub(b.channel);
    {  // The public floors are listed; the hidden ones are not.
      grpc::ClientContext ctx;
      proto::ListAreasResponse l;
      ASSERT_TRUE(areas->ListAreas(&ctx, {}, &l).ok());
      std::vector<std::string> names;
      for (const auto& a : l.areas()) names.push_back(a.name());
      EXPECT_EQ(names, (std::vector<std::string>{"demo", "floor_5", "floor_6"}));
    }
    {  // A hidden floor's map has no coordinate; no picture, no depth.
      grpc::ClientContext ctx;
      proto::GetAreaRequest q;
      q.set_name("pg_test_001");
      proto::GetAreaResponse g;
      ASSERT_TRUE(areas->GetArea(&ctx, q, &g).ok());
      EXPECT_GT(g.area().topo_map().nodes_size(), 0);
      EXPECT_EQ(g.area().resolution(), 0);
      for (const proto::Node& n : g.area().topo_map().nodes()) EXPECT_EQ(n.x(), 0);
      grpc::ClientContext ctx2;
      proto::RenderDepthRequest d;
      d.set_area("pg_test_001");
      proto::DepthImage img;
      EXPECT_EQ(areas->RenderDepth(&ctx2, d, &img).error_code(), StatusCode::PERMISSION_DENIED);
    }
    if (run == 0) {
      // The expert on the hidden floors: it succeeds on 96 % of generated floors' tasks
      // (docs/floors.md), here on at least 9 of 12.
      proto::SubmissionStatus sub;
      ASSERT_TRUE(b.Submit("alice-token-1", "test", "expert", "Expert", &sub, "pg").ok());
      const proto::GetSubmissionResponse g = b.WaitEnd(sub.job().id());
      ASSERT_EQ(g.submission().job().state(), proto::JOB_DONE);
      EXPECT_EQ(g.score().success().attempts(), 12);
      EXPECT_GE(g.score().success().successes(), 9);
      EXPECT_EQ(g.score().per_area().at("pg_test_003").attempts(), 4);
      EXPECT_EQ(g.score().outcomes(), "") << "no per-episode outcome of a hidden split";
      EXPECT_EQ(g.submission().job().spec().seed(), 0u) << "a hidden split's seed is cleared";
    } else {
      EXPECT_EQ(fs::last_write_time(folder / "pg_test_002.mat"), mtime)
          << "a restart keeps the floors written";
    }
  }
  EXPECT_EQ(digest[0], digest[1]);
  // Another database, another secret: other hidden floors; the public ones stay.
  testing::RunningServer other = testing::StartServer(
      {"--workers", "1", "--suites", suites.string(), "--procgen", "--db",
       (tmp_.path() / "other.sqlite").string(), "--hidden-maps", hidden_.string()});
  ASSERT_FALSE(other.address.empty());
  const proto::ListSuitesResponse r = Board(other.address).Suites();
  EXPECT_NE(FindSplit(r, "pg", "test")->digest(), digest[0]);
  EXPECT_EQ(FindSplit(r, "pg", "val")->digest(), val.digest());
  EXPECT_NE(testing::ReadFile(tmp_.path() / "other.sqlite.procgen/pg/test/pg_test_001.png"),
            testing::ReadFile(db_.string() + ".procgen/pg/test/pg_test_001.png"));
}

// Bob's remote agent's start of a submission to demo-v1's hidden split, with small images.
proto::AgentMessage SuiteStart() {
  proto::AgentMessage m;
  m.mutable_start()->set_suite("demo-v1");
  m.mutable_start()->set_split("test");
  m.mutable_start()->mutable_entry()->set_name("bob's net");
  m.mutable_start()->mutable_spec()->set_agent("bobnet");
  m.mutable_start()->set_width(32);
  m.mutable_start()->set_height(24);
  return m;
}

TEST_F(LeaderboardTest, ARemoteAgentSubmitsToTheHiddenSplit) {
  testing::RunningServer server = Start();
  ASSERT_FALSE(server.address.empty());
  Board b(server.address);
  auto stub = proto::RemoteAgent::NewStub(b.channel);
  {  // The split fixes the spec: one that names areas is refused.
    grpc::ClientContext ctx;
    b.Prepare(ctx, "bob-token-22");
    auto stream = stub->Run(&ctx);
    proto::AgentMessage m = SuiteStart();
    m.mutable_start()->mutable_spec()->add_areas("demo");
    ASSERT_TRUE(stream->Write(m));
    stream->WritesDone();
    proto::ServerMessage sm;
    while (stream->Read(&sm)) {
    }
    const grpc::Status s = stream->Finish();
    EXPECT_EQ(s.error_code(), StatusCode::INVALID_ARGUMENT);
    EXPECT_EQ(s.error_message().rfind("start.spec: a suite's split fixes", 0), 0u)
        << s.error_message();
  }
  grpc::ClientContext ctx;
  b.Prepare(ctx, "bob-token-22");
  auto stream = stub->Run(&ctx);
  ASSERT_TRUE(stream->Write(SuiteStart()));
  proto::ServerMessage sm;
  std::string id;
  int episodes = 0, observations = 0;
  while (stream->Read(&sm)) {
    if (sm.has_started()) {
      id = sm.started().id();
      EXPECT_EQ(sm.started().suite(), "demo-v1");
      EXPECT_EQ(sm.started().method(), "remote");
      EXPECT_EQ(sm.started().spec().seed(), 0u);
    } else if (sm.has_episode()) {
      ++episodes;
      EXPECT_GE(sm.episode().plan_size(), 2) << "the plan, as for any remote run";
    } else if (sm.has_observation()) {
      ++observations;
      EXPECT_EQ(sm.observation().depth().width(), 32);
      proto::AgentMessage a;
      a.mutable_action()->set_episode(sm.observation().episode());
      a.mutable_action()->set_step(sm.observation().step());
      a.mutable_action()->set_v(0.3);
      ASSERT_TRUE(stream->Write(a));
    } else if (sm.has_finished()) {
      stream->WritesDone();
    }
  }
  ASSERT_TRUE(stream->Finish().ok());
  EXPECT_EQ(episodes, 32);
  EXPECT_GT(observations, 32);
  proto::GetSubmissionResponse g;
  ASSERT_TRUE(b.Get(id, &g).ok());
  EXPECT_EQ(g.submission().job().state(), proto::JOB_DONE);
  EXPECT_EQ(g.submission().job().entry().name(), "bob's net");
  EXPECT_EQ(g.submission().quota(), "1 of 2 left today");
  proto::StandingsResponse st;
  ASSERT_TRUE(b.Standings("test", &st).ok());
  ASSERT_EQ(st.rows_size(), 1);
  EXPECT_EQ(st.rows(0).job().method(), "remote");
  EXPECT_EQ(st.rows(0).score().success().attempts(), 32);

  // A run the server cut (stopped mid-run) failed by the server's fault: it does not count.
  {
    grpc::ClientContext cut;
    b.Prepare(cut, "bob-token-22");
    auto second = stub->Run(&cut);
    ASSERT_TRUE(second->Write(SuiteStart()));
    proto::ServerMessage first;
    while (second->Read(&first) && !first.has_observation()) {
    }
    server.process->Kill(SIGTERM);
    while (second->Read(&first)) {
    }
    second->Finish();
    EXPECT_EQ(server.process->Wait(), 0);
  }
  testing::RunningServer again = Start();
  ASSERT_FALSE(again.address.empty());
  Board b2(again.address);
  proto::ListSubmissionsResponse list;
  ASSERT_TRUE(b2.List("demo-v1", "test", "bob", &list).ok());
  ASSERT_EQ(list.submissions_size(), 2);
  EXPECT_EQ(list.submissions(0).job().state(), proto::JOB_FAILED);
  EXPECT_NE(
      list.submissions(0).summary().find("the server stopped (SIGTERM) during this remote run"),
      std::string::npos)
      << list.submissions(0).summary();
  EXPECT_EQ(list.submissions(0).quota(), "1 of 2 left today");
  again.process->Kill(SIGTERM);
  EXPECT_EQ(again.process->Wait(), 0) << "a clean exit (under the sanitizers: no leak, no error)";
}

TEST_F(LeaderboardTest, BadRequestsNameTheField) {
  testing::RunningServer server = Start();
  ASSERT_FALSE(server.address.empty());
  Board b(server.address);
  proto::SubmissionStatus out;
  struct Case {
    std::string token, suite, split, agent, name, url;
    StatusCode code;
    std::string message;  // its start
  };
  const std::vector<Case> cases = {
      {"", "demo-v1", "val", "expert", "x", "", StatusCode::UNAUTHENTICATED,
       "authorization: missing"},
      {"alice-token-1", "nope", "val", "expert", "x", "", StatusCode::NOT_FOUND,
       "suite: unknown suite 'nope' (this server has: demo-v1, graphnav-v1, procgen-v1)"},
      {"alice-token-1", "demo-v1", "dev", "expert", "x", "", StatusCode::NOT_FOUND,
       "split: demo-v1 has no split 'dev' (it has: test, val)"},
      {"alice-token-1", "graphnav-v1", "val", "expert", "x", "", StatusCode::FAILED_PRECONDITION,
       "split: graphnav-v1/val is unavailable: area area_1 is not hosted here (--maps)"},
      {"alice-token-1", "demo-v1", "val", "expert", "", "", StatusCode::INVALID_ARGUMENT,
       "entry.name: empty"},
      {"alice-token-1", "demo-v1", "val", "expert", std::string(65, 'n'), "",
       StatusCode::INVALID_ARGUMENT, "entry.name: over 64 characters"},
      {"alice-token-1", "demo-v1", "val", "expert", "x", "ftp://x", StatusCode::INVALID_ARGUMENT,
       "entry.url: 'ftp://x' is not an http(s) address"},
      {"alice-token-1", "demo-v1", "val", "", "x", "", StatusCode::INVALID_ARGUMENT,
       "agent: empty (a built-in agent of the server)"},
      {"alice-token-1", "demo-v1", "val", "nobody", "x", "", StatusCode::INVALID_ARGUMENT,
       "agent: unknown agent 'nobody'"},
  };
  for (const Case& c : cases) {
    grpc::ClientContext ctx;
    b.Prepare(ctx, c.token);
    proto::SubmitEntryRequest q;
    q.set_suite(c.suite);
    q.set_split(c.split);
    q.set_agent(c.agent);
    q.mutable_entry()->set_name(c.name);
    q.mutable_entry()->set_url(c.url);
    proto::SubmitEntryResponse r;
    const grpc::Status s = proto::Leaderboard::NewStub(b.channel)->Submit(&ctx, q, &r);
    EXPECT_EQ(s.error_code(), c.code) << c.message << " / " << s.error_message();
    EXPECT_EQ(s.error_message().rfind(c.message, 0), 0u) << s.error_message();
  }
  proto::ListSubmissionsResponse list;
  grpc::Status s = b.List("demo-v1", "", "mallory", &list);
  EXPECT_EQ(s.error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message(), "owner: unknown owner 'mallory' (not a token's name)");
  s = b.List("", "val", "", &list);
  EXPECT_EQ(s.error_message(), "split: give its suite too");
  proto::StandingsResponse st;
  s = b.Standings("dev", &st);
  EXPECT_EQ(s.error_code(), StatusCode::NOT_FOUND);
  proto::GetSubmissionResponse g;
  s = b.Get("job-999999-000000", &g);
  EXPECT_EQ(s.error_code(), StatusCode::NOT_FOUND);
  {  // A plain job is not a submission.
    grpc::ClientContext ctx;
    b.Prepare(ctx, "alice-token-1");
    proto::SubmitRequest q;
    q.mutable_spec()->add_areas("demo");
    q.mutable_spec()->set_agent("expert");
    q.mutable_spec()->mutable_tasks()->mutable_random()->set_count(1);
    proto::SubmitResponse r;
    ASSERT_TRUE(proto::Benchmark::NewStub(b.channel)->Submit(&ctx, q, &r).ok());
    s = b.Get(r.job().id(), &g);
    EXPECT_EQ(s.error_code(), StatusCode::NOT_FOUND);
    EXPECT_EQ(s.error_message(), "id: '" + r.job().id() + "' is a job, not a submission");
  }
  // A malformed suite folder stops the server at start, naming the file and field.
  const fs::path suites = tmp_.path() / "suites";
  fs::create_directories(suites);
  std::ofstream(suites / "broken.yaml") << "name: broken\nversion: 1\nsplits: [{name: a}]\n";
  testing::ChildProcess bad((testing::BinaryDir() / "gnbench-server").string(),
                            {"--port", "0", "--suites", suites.string()});
  EXPECT_EQ(bad.Wait(), 2);
  server.process->Kill(SIGTERM);
  EXPECT_EQ(server.process->Wait(), 0) << "a clean exit (under the sanitizers: no leak, no error)";
}

TEST_F(LeaderboardTest, AWeightSubmissionRunsTheSubmittersNetworksCheckedAsTheLoaderDoes) {
  testing::RunningServer server = Start();
  ASSERT_FALSE(server.address.empty());
  Board b(server.address);
  const std::string cli = "GNBENCH_TOKEN=alice-token-1 " +
                          (testing::BinaryDir() / "gnbench").string() + " --server " + b.address;
  const fs::path models = testing::SourceDir() / "models" / "compact";
  // The committed networks uploaded as a submitter's own run exactly as the built-in gtl.
  auto r = testing::RunCommand(cli +
                                   " submit --suite demo-v1 --split val --agent gtl --name Mine "
                                   "--weights " +
                                   models.string(),
                               false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string mine = r.output.substr(0, r.output.find('\n'));
  proto::SubmissionStatus builtin;
  ASSERT_TRUE(b.Submit("alice-token-1", "val", "gtl", "Built-in", &builtin).ok());
  const proto::GetSubmissionResponse a = b.WaitEnd(mine), c = b.WaitEnd(builtin.job().id());
  ASSERT_EQ(a.submission().job().state(), proto::JOB_DONE) << a.submission().summary();
  EXPECT_EQ(a.submission().job().method(), "weights");
  EXPECT_EQ(a.submission().job().weights().size(), 64u);
  EXPECT_TRUE(
      fs::is_directory(fs::path(db_.string() + ".weights") / a.submission().job().weights()));
  EXPECT_EQ(Bytes(a.score()), Bytes(c.score()));
  // Another set (the first member of each ensemble only) runs as itself.
  const fs::path firsts = tmp_.path() / "firsts";
  fs::create_directories(firsts);
  for (const char* n : {"cf.gnw", "fd.gnw", "tl.gnw", "tr.gnw", "s.gnw"})
    fs::copy_file(models / n, firsts / n);
  r = testing::RunCommand(cli +
                              " submit --suite demo-v1 --split val --agent gtl --name Firsts "
                              "--weights " +
                              firsts.string(),
                          false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const proto::GetSubmissionResponse f = b.WaitEnd(r.output.substr(0, r.output.find('\n')));
  EXPECT_NE(f.submission().job().weights(), a.submission().job().weights());
  EXPECT_NE(f.score().outcomes(), a.score().outcomes()) << "other networks, other episodes";

  // Bad sets, each refused naming the file and what is wrong.
  const fs::path bad = tmp_.path() / "bad";
  fs::create_directories(bad);
  for (const char* n : {"cf.gnw", "fd.gnw", "tl.gnw", "tr.gnw", "s.gnw"})
    fs::copy_file(models / n, bad / n);
  auto refusal = [&](const std::string& agent) {
    auto out = testing::RunCommand(cli + " submit --suite demo-v1 --split val --agent " + agent +
                                   " --name Bad --weights " + bad.string());
    EXPECT_EQ(out.exit_code, 2) << out.output;
    return out.output;
  };
  {
    const std::string bytes = testing::ReadFile(models / "cf.gnw");
    std::ofstream(bad / "cf.gnw", std::ios::binary) << bytes.substr(0, 1000);
  }
  EXPECT_NE(refusal("gtl").find("INVALID_ARGUMENT: weights: cf.gnw: truncated header"),
            std::string::npos);
  fs::copy_file(models / "cf.gnw", bad / "cf.gnw", fs::copy_options::overwrite_existing);
  fs::copy_file(models / "tl.gnw", bad / "cf.2.gnw");
  EXPECT_NE(refusal("gtl").find("weights: cf.2.gnw: network: 'tl', expected 'cf'"),
            std::string::npos);
  fs::copy_file(models / "cf.fixture.gnw", bad / "cf.2.gnw", fs::copy_options::overwrite_existing);
  EXPECT_NE(refusal("gtl").find("weights: cf.2.gnw: kind: 'fixture' is not a behaviour network"),
            std::string::npos);
  fs::remove(bad / "cf.2.gnw");
  EXPECT_NE(refusal("graphnav").find("weights: gln.gnw: cannot read"), std::string::npos)
      << "graphnav needs the GLN too";
  EXPECT_NE(refusal("expert").find(
                "INVALID_ARGUMENT: chunk 0.agent: weights are only for the agents gtl, graphnav "
                "and graphnav_pf"),
            std::string::npos);
  {  // No path, no other file than a network's; no upload without a token.
    for (const char* token : {"alice-token-1", ""}) {
      grpc::ClientContext ctx;
      b.Prepare(ctx, token);
      proto::WeightSet set;
      auto writer = proto::Leaderboard::NewStub(b.channel)->UploadWeights(&ctx, &set);
      proto::WeightChunk chunk;
      chunk.set_agent("gtl");
      chunk.set_name("../cf.gnw");
      chunk.set_data("x");
      writer->Write(chunk);
      writer->WritesDone();
      const grpc::Status s = writer->Finish();
      if (*token) {
        EXPECT_EQ(s.error_code(), StatusCode::INVALID_ARGUMENT);
        EXPECT_EQ(s.error_message().rfind("chunk 0.name: '../cf.gnw' is not a network file", 0), 0u)
            << s.error_message();
      } else {
        EXPECT_EQ(s.error_code(), StatusCode::UNAUTHENTICATED);
      }
    }
    grpc::ClientContext ctx;
    b.Prepare(ctx, "alice-token-1");
    proto::SubmitEntryRequest q;
    q.set_suite("demo-v1");
    q.set_split("val");
    q.set_agent("gtl");
    q.mutable_entry()->set_name("Unknown set");
    q.set_weights(std::string(64, 'a'));
    proto::SubmitEntryResponse resp;
    const grpc::Status s = proto::Leaderboard::NewStub(b.channel)->Submit(&ctx, q, &resp);
    EXPECT_EQ(s.error_code(), StatusCode::NOT_FOUND);
    EXPECT_EQ(s.error_message(), "weights: no weight set '" + std::string(64, 'a') +
                                     "' on this server (send it with UploadWeights)");
  }
  EXPECT_FALSE(fs::exists(tmp_.path() / "cf.gnw"));
  // Too large for the server's limit.
  server.process->Kill(SIGTERM);
  server.process->Wait();
  testing::RunningServer small = Start({"--max-weights-bytes", "1000000"});
  ASSERT_FALSE(small.address.empty());
  r = testing::RunCommand(
      "GNBENCH_TOKEN=alice-token-1 " + (testing::BinaryDir() / "gnbench").string() + " --server " +
      small.address + " submit --suite demo-v1 --split val --agent gtl --name Big --weights " +
      models.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("RESOURCE_EXHAUSTED: weights: over the server's limit of 1000000 bytes "
                          "(--max-weights-bytes)"),
            std::string::npos)
      << r.output;
  for (const auto& e : fs::directory_iterator(db_.string() + ".weights"))
    EXPECT_EQ(e.path().filename().string().rfind("upload-", 0), std::string::npos)
        << "a refused upload leaves nothing behind";
}

TEST(LeaderboardShared, GraphNavV1ValOnTheSharedAreas) {
  GNBENCH_REQUIRE_SHARED_MAPS();
  testing::RunningServer server =
      testing::StartServer({"--workers", "2", "--maps", testing::SharedMapsDir().string()});
  ASSERT_FALSE(server.address.empty());
  Board b(server.address);
  const proto::ListSuitesResponse suites = b.Suites();
  const proto::SuiteSplit* val = FindSplit(suites, "graphnav-v1", "val");
  ASSERT_TRUE(val);
  EXPECT_TRUE(val->available()) << val->unavailable();
  int authors = 0;
  for (const std::string& a : testing::kSharedAreas) authors += CountTasks(testing::SharedTasks(a));
  EXPECT_EQ(val->episodes(), authors) << "every authors' task of the four areas";
  const proto::SuiteSplit* test = FindSplit(suites, "graphnav-v1", "test");
  ASSERT_TRUE(test);
  EXPECT_FALSE(test->available());
  EXPECT_EQ(test->unavailable(), "no hidden areas on this server (--hidden-maps)");
  proto::SubmissionStatus sub;
  ASSERT_TRUE(b.Submit("", "val", "expert", "Expert", &sub, "graphnav-v1").ok());
  EXPECT_EQ(sub.job().total(), authors);
  EXPECT_EQ(sub.job().spec().areas_size(), 4);
  // It runs; a few episodes are enough here (the whole split is measured in docs/leaderboard.md).
  for (int i = 0; i < 1200; ++i) {
    proto::GetSubmissionResponse g;
    ASSERT_TRUE(b.Get(sub.job().id(), &g).ok());
    if (g.submission().job().done() >= 4) {
      EXPECT_EQ(g.submission().summary().rfind("running: ", 0), 0u);
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ADD_FAILURE() << "no episode finished";
}

}  // namespace
}  // namespace gnbench
