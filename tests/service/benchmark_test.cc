// The Benchmark service end to end over loopback: every client command against a real
// gnbench-server, reports equal to gnbench-eval's for the same spec, several clients at once,
// fair sharing of the workers and recovery after kill -9 (bad requests:
// benchmark_bad_requests_test.cc).
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <future>
#include <thread>

#include "proto/gnbench.grpc.pb.h"
#include "server/jobs/episode_codec.h"
#include "tests/service/benchmark_support.h"
#include "tests/support/jobs_client.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

namespace fs = std::filesystem;
using testing::RunCommand;
using namespace benchmark_testing;
using testing::RandomSpec;
using testing::Stub;
using testing::Submit;

// The job's reports in every format, its watch on a terminal, and the job listing: gnbench-eval's
// bytes for the same spec.
void CheckReports(const std::string& address, const std::string& id, const fs::path& tmp) {
  int rc = -1;
  const fs::path eval = EvalReport(tmp / "eval", "--area demo --tasks authors --seed 0");
  for (const auto& [format, file] : {std::pair<std::string, std::string>{"json", "report.json"},
                                     {"md", "report.md"},
                                     {"csv", "episodes.csv"}}) {
    const fs::path out = tmp / ("server." + format);
    Gnbench(address, "report " + id + " --format " + format + " -o " + out.string(), &rc);
    EXPECT_EQ(rc, 0);
    EXPECT_EQ(testing::ReadFile(out), testing::ReadFile(eval / file))
        << format << " differs from gnbench-eval's";
  }
  // On a terminal (script(1) gives it one): a progress bar with the ETA.
  const std::string tty = RunCommand("script -qec '" + (testing::BinaryDir() / "gnbench").string() +
                                     " --server " + address + " watch " + id + "' /dev/null")
                              .output;
  EXPECT_NE(tty.find("[##############################] 24/24  success 100.0%  ETA 0s"),
            std::string::npos)
      << tty;
  // To standard output too, Markdown by default.
  EXPECT_EQ(Gnbench(address, "report " + id, &rc, false), testing::ReadFile(eval / "report.md"));
  const std::string jobs = Gnbench(address, "jobs", &rc);
  EXPECT_EQ(rc, 0);
  EXPECT_NE(jobs.find(id + " anonymous  done       expert         demo                     "
                           "24/24   100.0%"),
            std::string::npos)
      << jobs;
}

// run: gate on the success rate, JUnit for CI; room starts and other protocols as gnbench-eval's.
void CheckRun(const std::string& address, const fs::path& tmp) {
  int rc = -1;
  const fs::path junit = tmp / "junit.xml";
  const std::string ok =
      Gnbench(address,
              "run --area demo --tasks random:6 --seed 4 --format json -o " +
                  (tmp / "run.json").string() + " --min-success 0.9 --junit " + junit.string(),
              &rc);
  EXPECT_EQ(rc, 0) << ok;
  EXPECT_EQ(
      testing::ReadFile(tmp / "run.json"),
      testing::ReadFile(EvalReport(tmp / "eval_random", "--area demo --tasks random:6 --seed 4") /
                        "report.json"));
  // Room starts: the same tasks and report as gnbench-eval's.
  Gnbench(address,
          "run --area demo --tasks random:4 --random-starts room --seed 4 --format json -o " +
              (tmp / "room.json").string(),
          &rc);
  EXPECT_EQ(rc, 0);
  const std::string room_json = testing::ReadFile(tmp / "room.json");
  EXPECT_EQ(
      room_json,
      testing::ReadFile(EvalReport(tmp / "eval_room",
                                   "--area demo --tasks random:4 --random-starts room --seed 4") /
                        "report.json"));
  EXPECT_NE(room_json.find("\"task_spec\": \"random:4,starts=room\""), std::string::npos)
      << room_json.substr(0, 400);
  // Another protocol travels in the job spec: gnbench's rules, the same report as gnbench-eval's.
  for (const std::string protocol : {"gnbench", "neighbour"}) {
    const fs::path got = tmp / (protocol + ".json");
    Gnbench(address,
            "run --area demo --agent gtl --tasks random:4 --seed 4 --protocol " + protocol +
                " --format json -o " + got.string(),
            &rc);
    EXPECT_EQ(rc, 0);
    const std::string report = testing::ReadFile(got);
    EXPECT_EQ(report, testing::ReadFile(EvalReport(tmp / ("eval_" + protocol),
                                                   "--area demo --agent gtl --tasks random:4 "
                                                   "--seed 4 --protocol " +
                                                       protocol) /
                                        "report.json"));
    EXPECT_NE(report.find("\"protocol\": \"" + protocol + "\""), std::string::npos)
        << report.substr(0, 400);
  }
  const std::string xml = testing::ReadFile(junit);
  EXPECT_NE(xml.find("<testsuite name=\"demo\" tests=\"6\" failures=\"0\">"), std::string::npos)
      << xml;
  EXPECT_NE(xml.find("name=\"task_5\""), std::string::npos) << xml;
  // Three steps are too few to reach any goal: every episode fails and run exits 1.
  const std::string low =
      Gnbench(address,
              "run --area demo --tasks random:3 --seed 4 --max-steps 3 --min-success 0.5 --junit " +
                  junit.string() + " -o " + (tmp / "low.md").string(),
              &rc);
  EXPECT_EQ(rc, 1) << low;
  EXPECT_NE(low.find("below --min-success"), std::string::npos) << low;
  EXPECT_NE(testing::ReadFile(junit).find("<failure message=\"step limit\">"), std::string::npos);
}

// An explicit task list: gnbench-eval's tasks.json, sent as structured tasks.
void CheckTaskList(const std::string& address, const fs::path& tmp) {
  int rc = -1;
  const fs::path list = tmp / "eval_random" / "tasks.json";
  const std::string from_list =
      Trim(Gnbench(address, "submit --area demo --tasks " + list.string(), &rc, false));
  ASSERT_EQ(rc, 0) << from_list;
  EXPECT_EQ(Gnbench(address, "watch " + from_list, &rc).find("episode 6/6") != std::string::npos,
            true);
  const std::string csv = Gnbench(address, "report " + from_list + " --format csv", &rc, false);
  EXPECT_EQ(csv, testing::ReadFile(tmp / "eval_random" / "episodes.csv"));
}

// A real area, and a job over two areas whose per-area reports are the single-area ones.
void CheckTwoAreas(const std::string& address, const fs::path& tmp) {
  int rc = -1;
  const std::string two = Trim(
      Gnbench(address, "submit --area demo --area area_3 --tasks random:5 --seed 2", &rc, false));
  ASSERT_EQ(rc, 0) << two;
  Gnbench(address, "watch " + two, &rc);
  EXPECT_EQ(rc, 0);
  grpc::ClientContext ctx;
  proto::ReportRequest q;
  q.set_job(two);
  proto::JobReport r;
  ASSERT_TRUE(Stub(address)->GetReport(&ctx, q, &r).ok());
  ASSERT_EQ(r.areas_size(), 2);
  const fs::path e3 = EvalReport(tmp / "eval_area_3", "--area area_3 --tasks random:5 --seed 2");
  EXPECT_EQ(r.areas(1).json(), testing::ReadFile(e3 / "report.json"));
  EXPECT_EQ(r.areas(1).markdown(), testing::ReadFile(e3 / "report.md"));
  const fs::path ed = EvalReport(tmp / "eval_demo", "--area demo --tasks random:5 --seed 2");
  EXPECT_EQ(r.areas(0).json(), testing::ReadFile(ed / "report.json"));
  EXPECT_EQ(r.job().total(), 10);
  EXPECT_EQ(r.success().attempts(), 10);
}

// cancel: a long job, cancelled while it runs, ends cancelled and has no report.
void CheckCancel(const std::string& address) {
  int rc = -1;
  const std::string longjob =
      Trim(Gnbench(address, "submit --area demo --tasks random:400 --seed 9", &rc, false));
  ASSERT_EQ(rc, 0);
  const std::string cancelled = Gnbench(address, "cancel " + longjob, &rc);
  EXPECT_EQ(rc, 0) << cancelled;
  EXPECT_NE(cancelled.find(longjob + " cancelled"), std::string::npos) << cancelled;
  const std::string watch_cancelled = Gnbench(address, "watch " + longjob, &rc);
  EXPECT_EQ(rc, 4) << watch_cancelled;
  EXPECT_NE(watch_cancelled.find("ended cancelled: cancelled by anonymous"), std::string::npos)
      << watch_cancelled;
  const std::string no_report = Gnbench(address, "report " + longjob, &rc);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(no_report.find("FAILED_PRECONDITION: job: " + longjob + " is JOB_CANCELLED"),
            std::string::npos)
      << no_report;
}

TEST(Benchmark, EveryClientCommandAgainstARealServerMatchesGnbenchEval) {
  std::vector<std::string> args = {"--workers", "2"};
  if (testing::HaveSharedMaps())
    args.insert(args.end(), {"--maps", testing::SharedMapsDir().string()});
  testing::RunningServer server = testing::StartServer(args);
  ASSERT_FALSE(server.address.empty());
  testing::TempDir tmp;
  int rc = -1;
  const std::string id =
      Trim(Gnbench(server.address, "submit --area demo --tasks authors --seed 0", &rc, false));
  ASSERT_EQ(rc, 0) << id;
  // The first job of a database: row 1 and the database's random tag (ids are never reused).
  ASSERT_EQ(id.size(), 17u) << id;
  EXPECT_EQ(id.rfind("job-000001-", 0), 0u) << id;
  const std::string watched = Gnbench(server.address, "watch " + id, &rc);
  EXPECT_EQ(rc, 0) << watched;
  EXPECT_NE(watched.find("episode 24/24"), std::string::npos)
      << watched;  // plain lines: not a terminal
  ASSERT_NO_FATAL_FAILURE(CheckReports(server.address, id, tmp.path()));
  ASSERT_NO_FATAL_FAILURE(CheckRun(server.address, tmp.path()));
  ASSERT_NO_FATAL_FAILURE(CheckTaskList(server.address, tmp.path()));
  if (testing::HaveSharedMaps()) ASSERT_NO_FATAL_FAILURE(CheckTwoAreas(server.address, tmp.path()));
  ASSERT_NO_FATAL_FAILURE(CheckCancel(server.address));
  server.process->Kill(SIGTERM);
  EXPECT_EQ(server.process->Wait(), 0) << "the server did not stop cleanly";
}

TEST(Benchmark, FourClientsAtOnceAllGetTheirOwnCorrectReports) {
  testing::RunningServer server = testing::StartServer({"--workers", "2"});
  ASSERT_FALSE(server.address.empty());
  testing::TempDir tmp;
  std::vector<std::future<testing::CommandResult>> runs;
  for (int i = 0; i < 4; ++i) {
    runs.push_back(std::async(std::launch::async, [&, i] {
      return RunCommand((testing::BinaryDir() / "gnbench").string() + " --server " +
                        server.address + " run --area demo --tasks random:8 --seed " +
                        std::to_string(10 + i) + " --format json -o " +
                        (tmp.path() / ("client" + std::to_string(i) + ".json")).string());
    }));
  }
  for (int i = 0; i < 4; ++i) {
    const auto r = runs[i].get();
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const fs::path eval =
        EvalReport(tmp.path() / ("eval" + std::to_string(i)),
                   "--area demo --tasks random:8 --seed " + std::to_string(10 + i));
    EXPECT_EQ(testing::ReadFile(tmp.path() / ("client" + std::to_string(i) + ".json")),
              testing::ReadFile(eval / "report.json"))
        << "client " << i;
  }
}

TEST(Benchmark, JobsShareTheWorkersFairly) {
  // One worker, two jobs submitted together: episodes alternate, so neither waits for the other.
  testing::RunningServer server = testing::StartServer({"--workers", "1"});
  ASSERT_FALSE(server.address.empty());
  proto::JobInfo a, b;
  ASSERT_TRUE(Submit(server.address, RandomSpec("demo", 30, 1), &a).ok());
  ASSERT_TRUE(Submit(server.address, RandomSpec("demo", 30, 2), &b).ok());
  int worst_gap = 0, samples = 0;
  for (;;) {
    grpc::ClientContext ctx;
    proto::ListJobsResponse r;
    ASSERT_TRUE(Stub(server.address)->ListJobs(&ctx, {}, &r).ok());
    ASSERT_EQ(r.jobs_size(), 2);
    EXPECT_EQ(r.jobs(0).id(), b.id());  // newest first
    worst_gap = std::max(worst_gap, std::abs(r.jobs(0).done() - r.jobs(1).done()));
    ++samples;
    if (r.jobs(0).state() == proto::JOB_DONE && r.jobs(1).state() == proto::JOB_DONE) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_GT(samples, 3);
  EXPECT_LE(worst_gap, 2) << "one job ran ahead of the other";
}

using testing::CountEpisodes;

TEST(Benchmark, KilledMidJobTheRestartedServerFinishesWithAByteIdenticalReport) {
  testing::TempDir tmp;
  const fs::path db = tmp.path() / "jobs.db";
  const proto::JobSpec spec = RandomSpec("demo", 60, 5);
  std::string id;
  int stored_at_kill = 0;
  {
    testing::RunningServer server = testing::StartServer({"--workers", "1", "--db", db.string()});
    ASSERT_FALSE(server.address.empty());
    proto::JobInfo job;
    ASSERT_TRUE(Submit(server.address, spec, &job).ok());
    id = job.id();
    grpc::ClientContext ctx;
    proto::WatchRequest q;
    q.set_job(id);
    auto reader = Stub(server.address)->Watch(&ctx, q);
    proto::JobEvent e;
    while (reader->Read(&e) && e.job().done() < 8) {
    }
    ASSERT_GE(e.job().done(), 8);
    server.process->Kill(SIGKILL);
    server.process->Wait();
    ctx.TryCancel();
    stored_at_kill = CountEpisodes(db, id);
    EXPECT_GE(stored_at_kill, 8);  // every reported episode was committed first
    EXPECT_LT(stored_at_kill, 60) << "the job finished before the kill; the test proves nothing";
  }
  testing::RunningServer again = testing::StartServer({"--workers", "1", "--db", db.string()});
  ASSERT_FALSE(again.address.empty());
  int rc = -1;
  const std::string watched = Gnbench(again.address, "watch " + id, &rc);
  EXPECT_EQ(rc, 0) << watched;
  EXPECT_NE(watched.find("episode 60/60"), std::string::npos) << watched;
  EXPECT_EQ(CountEpisodes(db, id), 60);
  const fs::path out = tmp.path() / "resumed.json";
  Gnbench(again.address, "report " + id + " --format json -o " + out.string(), &rc);
  EXPECT_EQ(rc, 0);
  const fs::path eval =
      EvalReport(tmp.path() / "uninterrupted", "--area demo --tasks random:60 --seed 5");
  EXPECT_EQ(testing::ReadFile(out), testing::ReadFile(eval / "report.json"));
  // And the finished job survives a further restart with the same report, built from the store.
  again.process->Kill(SIGTERM);
  EXPECT_EQ(again.process->Wait(), 0);
  testing::RunningServer third = testing::StartServer({"--workers", "1", "--db", db.string()});
  EXPECT_EQ(Gnbench(third.address, "report " + id + " --format json", &rc, false),
            testing::ReadFile(eval / "report.json"));
  EXPECT_NE(Gnbench(third.address, "jobs", &rc).find("done"), std::string::npos);
}

TEST(Benchmark, AStoredEpisodeRoundTripsExactly) {
  EpisodeRecord r;
  r.task_id = 7;
  r.area = "demo";
  r.agent = "expert";
  r.outcome = Outcome::kDeviation;
  r.reason = "deviated at node hallway_1-2r";
  r.plan_nodes = 12;
  r.difficulty = Difficulty::kII;
  r.plan_completion = 1.0 / 3.0;
  r.edges.push_back({4, Behavior::kTurnLeft, true, false});
  r.steps = 2;
  r.path_length = std::nextafter(1.0, 2.0);
  r.consistent_path = false;
  r.trace.push_back({0, {1.25, -3.5, 0.1}, 0.5, -0.25, 3, 1, 2, 2});
  const proto::EpisodeResult p = EncodeEpisode(r, 3);
  proto::EpisodeResult parsed;
  ASSERT_TRUE(parsed.ParseFromString(p.SerializeAsString()));
  const EpisodeRecord d = DecodeEpisode(parsed);
  EXPECT_EQ(EncodeEpisode(d, 3).SerializeAsString(), p.SerializeAsString());
  EXPECT_EQ(d.path_length, r.path_length);
  EXPECT_EQ(d.consistent_path, std::optional<bool>(false));
  ASSERT_EQ(d.trace.size(), 1u);
  EXPECT_EQ(d.trace[0].true_behavior, 2);
  parsed.set_outcome("teleported");
  EXPECT_THROW(DecodeEpisode(parsed), std::invalid_argument);
}

}  // namespace
}  // namespace gnbench
