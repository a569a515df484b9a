// Procgen splits run on floors drawn from the server's secret; graphnav-v1's val split on the
// shared areas.
#include "tests/service/leaderboard_fixture.h"

namespace gnbench {
namespace {

using namespace leaderboard_testing;
namespace fs = std::filesystem;
using grpc::StatusCode;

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

// Without --procgen the splits say how to have them.
void CheckUnavailableWithoutProcgen(const std::string& address, const fs::path& db) {
  const proto::ListSuitesResponse r = Board(address).Suites();
  for (const char* split : {"val", "test"}) {
    const proto::SuiteSplit* p = FindSplit(r, "pg", split);
    ASSERT_TRUE(p);
    EXPECT_FALSE(p->available());
    EXPECT_EQ(p->unavailable(), "its floors are generated only by a server started with --procgen");
  }
  const testing::CommandResult listed = testing::RunCommand(
      (testing::BinaryDir() / "gnbench").string() + " --server " + address + " suites");
  EXPECT_EQ(listed.exit_code, 0) << listed.output;
  EXPECT_NE(listed.output.find("(none); authors; unavailable: its floors are generated only by "
                               "a server started with --procgen\n"),
            std::string::npos)
      << listed.output;
  EXPECT_FALSE(fs::exists(db.string() + ".procgen"));
}

// The splits of a server with --procgen: the hidden split's floors and tasks, the public one's,
// and the 17-floor split past the areas a request may name.
void CheckProcgenSplits(Board& b, const proto::ListSuitesResponse& r, const fs::path& db) {
  const proto::SuiteSplit* test = FindSplit(r, "pg", "test");
  const proto::SuiteSplit& val = *FindSplit(r, "pg", "val");
  EXPECT_EQ(std::vector<std::string>(test->areas().begin(), test->areas().end()),
            (std::vector<std::string>{"pg_test_001", "pg_test_002", "pg_test_003"}));
  EXPECT_EQ(test->episodes(), 12) << "four tasks on each of three floors";
  int public_tasks = 0;
  for (const char* a : {"floor_5", "floor_6"})
    public_tasks += CountTasks(db.string() + ".procgen/pg/val/" + a + "_tasks.json");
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
      (testing::BinaryDir() / "gnbench").string() + " --server " + b.address + " suites");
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
}

// The public floors are listed, the hidden ones not; a hidden floor's map has no coordinate; no
// picture, no depth.
void CheckHiddenFloorReads(Board& b) {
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
}

// The expert on the hidden floors the fixed secret draws: it succeeds on all 12 tasks (on a floor
// drawn at random, on 75 % to 100 %: docs/floors.md).
void CheckExpertOnHiddenFloors(Board& b) {
  proto::SubmissionStatus sub;
  ASSERT_TRUE(b.Submit("alice-token-1", "test", "expert", "Alice's expert", &sub, "pg").ok());
  const proto::GetSubmissionResponse g = b.WaitEnd(sub.job().id());
  ASSERT_EQ(g.submission().job().state(), proto::JOB_DONE);
  EXPECT_EQ(g.score().success().attempts(), 12);
  EXPECT_EQ(g.score().success().successes(), 12);
  EXPECT_EQ(g.score().per_area().at("pg_test_003").attempts(), 4);
  EXPECT_EQ(g.score().outcomes(), "") << "no per-episode outcome of a hidden split";
  EXPECT_EQ(g.submission().job().spec().seed(), 0u) << "a hidden split's seed is cleared";
}

TEST_F(LeaderboardTest, ProcgenSplitsRunOnFloorsDrawnFromTheSecret) {
  const fs::path suites = ProcgenSuites(tmp_.path());
  {
    testing::RunningServer server = Start({"--suites", suites.string()});
    ASSERT_FALSE(server.address.empty());
    ASSERT_NO_FATAL_FAILURE(CheckUnavailableWithoutProcgen(server.address, db_));
  }
  // procgen-v1 would write 150 floors: this server reads pg and the demo suite alone.
  fs::remove(suites / "procgen-v1.yaml");
  // A fixed secret: every run of this test draws the same hidden floors (the database's own
  // secret, a random one, is tried last).
  const fs::path secret = tmp_.path() / "secret";
  std::ofstream(secret) << "procgen-test-secret\n";
  const fs::path folder = db_.string() + ".procgen/pg/test";
  std::string digest[2];
  proto::SuiteSplit val;
  fs::file_time_type written;
  for (int run = 0; run < 2; ++run) {
    testing::RunningServer server =
        Start({"--suites", suites.string(), "--procgen", "--leaderboard-secret", secret.string()});
    ASSERT_FALSE(server.address.empty());
    Board b(server.address);
    const proto::ListSuitesResponse r = b.Suites();
    const proto::SuiteSplit* test = FindSplit(r, "pg", "test");
    ASSERT_TRUE(test);
    ASSERT_TRUE(test->available()) << test->unavailable();
    val = *FindSplit(r, "pg", "val");
    ASSERT_TRUE(val.available()) << val.unavailable();
    ASSERT_NO_FATAL_FAILURE(CheckProcgenSplits(b, r, db_));
    digest[run] = test->digest();
    // demo-v1's hidden split stays on the --hidden-maps areas.
    const proto::SuiteSplit* demo_test = FindSplit(r, "demo-v1", "test");
    EXPECT_EQ(std::vector<std::string>(demo_test->areas().begin(), demo_test->areas().end()),
              (std::vector<std::string>{"annex", "vault"}));
    ASSERT_NO_FATAL_FAILURE(CheckHiddenFloorReads(b));
    if (run == 0) {
      written = fs::last_write_time(folder / "pg_test_002.mat");
      ASSERT_NO_FATAL_FAILURE(CheckExpertOnHiddenFloors(b));
    } else {
      EXPECT_EQ(fs::last_write_time(folder / "pg_test_002.mat"), written)
          << "a restart keeps the floors written";
    }
  }
  EXPECT_EQ(digest[0], digest[1]);
  // Another database, its own secret: other hidden floors; the public ones stay.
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
