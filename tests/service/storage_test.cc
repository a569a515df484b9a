// Storage faults survived, on a real gnbench-server and a real SQLite file: a second server on
// one database, the database deleted under a running server, a corrupt stored episode, the disk
// filling up mid-job (a small tmpfs; needs root, as CI runs), and a remote run cut by SIGTERM.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/mount.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <thread>

#include "proto/gnbench.grpc.pb.h"
#include "tests/support/jobs_client.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

using testing::Stub;
using testing::Submit;

proto::JobSpec DemoSpec(int count, unsigned seed) {
  return testing::RandomSpec("demo", count, seed);
}

// The job as ListJobs shows it.
proto::JobInfo Listed(const std::string& address, const std::string& id) {
  grpc::ClientContext ctx;
  proto::ListJobsRequest q;
  proto::ListJobsResponse r;
  EXPECT_TRUE(Stub(address)->ListJobs(&ctx, q, &r).ok());
  for (const auto& j : r.jobs())
    if (j.id() == id) return j;
  ADD_FAILURE() << "no job " << id;
  return {};
}

// Waits up to `seconds` for `pred` on the listed job.
bool WaitFor(const std::string& address, const std::string id, double seconds,
             const std::function<bool(const proto::JobInfo&)>& pred, proto::JobInfo* last) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    *last = Listed(address, id);
    if (pred(*last)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

grpc::Status Report(const std::string& address, const std::string& id, proto::JobReport* out) {
  grpc::ClientContext ctx;
  proto::ReportRequest q;
  q.set_job(id);
  return Stub(address)->GetReport(&ctx, q, out);
}

void Sql(const fs::path& db, const std::string& sql) {
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  char* err = nullptr;
  EXPECT_EQ(sqlite3_exec(h, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
  sqlite3_free(err);
  sqlite3_close(h);
}

TEST(Storage, ASecondServerOnOneDatabaseRefusesToStartNamingTheHolder) {
  testing::TempDir tmp;
  const fs::path db = tmp.path() / "jobs.db";
  testing::RunningServer first = testing::StartServer({"--workers", "1", "--db", db.string()});
  ASSERT_FALSE(first.address.empty());
  const auto r = testing::RunCommand((testing::BinaryDir() / "gnbench-server").string() +
                                     " --port 0 --workers 1 --db " + db.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--db " + db.string() + ": in use by another gnbench-server (pid " +
                          std::to_string(first.process->pid())),
            std::string::npos)
      << r.output;
  // The lock goes with its holder, however it ends: after kill -9 the next server starts.
  first.process->Kill(SIGKILL);
  first.process->Wait();
  testing::RunningServer next = testing::StartServer({"--workers", "1", "--db", db.string()});
  EXPECT_FALSE(next.address.empty());
}

TEST(Storage, ADeletedDatabaseStopsWorkAndNoJobIdIsEverReused) {
  testing::TempDir tmp;
  const fs::path db = tmp.path() / "jobs.db";
  std::string first_id;
  {
    testing::RunningServer server = testing::StartServer({"--workers", "1", "--db", db.string()});
    ASSERT_FALSE(server.address.empty());
    proto::JobInfo job;
    ASSERT_TRUE(Submit(server.address, DemoSpec(2, 1), &job).ok());
    first_id = job.id();
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(db.string() + suffix);
    const grpc::Status s = Submit(server.address, DemoSpec(2, 2), &job);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAVAILABLE) << s.error_message();
    EXPECT_NE(s.error_message().find("--db " + db.string() +
                                     ": the database file was deleted or replaced"),
              std::string::npos)
        << s.error_message();
    // Reads go on from memory.
    EXPECT_EQ(Listed(server.address, first_id).id(), first_id);
  }
  // A server on a database made anew at the same path gives new ids.
  testing::RunningServer again = testing::StartServer({"--workers", "1", "--db", db.string()});
  ASSERT_FALSE(again.address.empty());
  proto::JobInfo job;
  ASSERT_TRUE(Submit(again.address, DemoSpec(2, 1), &job).ok());
  EXPECT_EQ(job.id().rfind("job-000001-", 0), 0u) << job.id();
  EXPECT_NE(job.id(), first_id);
}

TEST(Storage, ACorruptStoredEpisodeIsDataLossNamingTheJobAndEpisode) {
  testing::TempDir tmp;
  const fs::path db = tmp.path() / "jobs.db";
  std::string id;
  {
    testing::RunningServer server = testing::StartServer({"--workers", "1", "--db", db.string()});
    proto::JobInfo job;
    ASSERT_TRUE(Submit(server.address, DemoSpec(3, 4), &job).ok());
    id = job.id();
    ASSERT_TRUE(WaitFor(
        server.address, id, 120,
        [](const proto::JobInfo& j) { return j.state() == proto::JOB_DONE; }, &job));
    server.process->Kill(SIGTERM);
    EXPECT_EQ(server.process->Wait(), 0);
  }
  Sql(db, "UPDATE episodes SET result = x'0aff01' WHERE job = '" + id + "' AND idx = 1");
  testing::RunningServer server = testing::StartServer({"--workers", "1", "--db", db.string()});
  ASSERT_FALSE(server.address.empty());
  proto::JobReport report;
  const grpc::Status s = Report(server.address, id, &report);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::DATA_LOSS) << s.error_message();
  EXPECT_NE(s.error_message().find("job " + id + ": episode 1: unreadable record"),
            std::string::npos)
      << s.error_message();
}

using testing::CountEpisodes;

TEST(Storage, ARemoteRunCutBySigtermRecordsWhatHappenedAndWhatWasStored) {
  testing::TempDir tmp;
  const fs::path db = tmp.path() / "jobs.db";
  std::string id;
  {
    testing::RunningServer server = testing::StartServer({"--workers", "1", "--db", db.string()});
    ASSERT_FALSE(server.address.empty());
    auto stub = proto::RemoteAgent::NewStub(
        grpc::CreateChannel(server.address, grpc::InsecureChannelCredentials()));
    grpc::ClientContext ctx;
    auto stream = stub->Run(&ctx);
    proto::AgentMessage start;
    auto* st = start.mutable_start();
    *st->mutable_spec() = DemoSpec(40, 3);
    st->mutable_spec()->set_agent("slow-agent");
    st->mutable_spec()->set_max_steps(5);
    st->set_width(32);
    st->set_height(24);
    ASSERT_TRUE(stream->Write(start));
    proto::ServerMessage m;
    int results = 0;
    while (stream->Read(&m)) {
      if (m.has_started()) id = m.started().id();
      if (m.has_result() && ++results == 12) server.process->Kill(SIGTERM);
      if (!m.has_observation()) continue;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));  // 0.5 s an episode
      proto::AgentMessage a;
      a.mutable_action()->set_episode(m.observation().episode());
      a.mutable_action()->set_step(m.observation().step());
      a.mutable_action()->set_w(0.3);
      if (!stream->Write(a)) break;
    }
    stream->Finish();
    EXPECT_EQ(server.process->Wait(), 0);
  }
  ASSERT_FALSE(id.empty());
  const int stored = CountEpisodes(db, id);
  EXPECT_GE(stored, 12);
  EXPECT_LT(stored, 40);
  testing::RunningServer again = testing::StartServer({"--workers", "1", "--db", db.string()});
  const proto::JobInfo job = Listed(again.address, id);
  EXPECT_EQ(job.state(), proto::JOB_FAILED);
  EXPECT_EQ(job.error(), "the server stopped (SIGTERM) during this remote run: " +
                             std::to_string(stored) + " of 40 episodes stored");
  EXPECT_EQ(job.done(), stored);
}

// A tmpfs of its own, unmounted by the destructor.
class SmallDisk {
 public:
  explicit SmallDisk(const fs::path& dir, const char* size) : dir_(dir) {
    fs::create_directories(dir);
    const std::string opts = std::string("size=") + size;
    mounted_ = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, opts.c_str()) == 0;
  }
  ~SmallDisk() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  // Writes zeros to `file` until the disk is full.
  void Fill(const fs::path& file) {
    std::ofstream out(file, std::ios::binary);
    const std::string block(64 * 1024, '\0');
    while (out.write(block.data(), block.size())) out.flush();
  }

 private:
  fs::path dir_;
  bool mounted_ = false;
};

// A remote run cannot be stored either: refused at its start, naming the database.
void CheckRemoteRunRefused(const std::string& address, const fs::path& db) {
  auto stub =
      proto::RemoteAgent::NewStub(grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  grpc::ClientContext ctx;
  auto stream = stub->Run(&ctx);
  proto::AgentMessage start;
  *start.mutable_start()->mutable_spec() = DemoSpec(2, 9);
  start.mutable_start()->mutable_spec()->set_agent("remote");
  ASSERT_TRUE(stream->Write(start));
  proto::ServerMessage m;
  EXPECT_FALSE(stream->Read(&m)) << m.ShortDebugString();
  const grpc::Status rs = stream->Finish();
  EXPECT_EQ(rs.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << rs.error_message();
  EXPECT_NE(rs.error_message().find("--db " + db.string()), std::string::npos)
      << rs.error_message();
}

// The report of the same job on a clean server without a database.
void FreshReport(const proto::JobSpec& spec, proto::JobReport* fresh) {
  testing::RunningServer clean = testing::StartServer({"--workers", "2"});
  proto::JobInfo j;
  ASSERT_TRUE(Submit(clean.address, spec, &j).ok());
  ASSERT_TRUE(WaitFor(
      clean.address, j.id(), 300,
      [](const proto::JobInfo& x) { return x.state() == proto::JOB_DONE; }, &j));
  ASSERT_TRUE(Report(clean.address, j.id(), fresh).ok());
}

TEST(Storage, AFullDiskPausesTheJobKeepsServingReadsAndResumesWhenSpaceReturns) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a tmpfs needs root (CI runs as root)";
  testing::TempDir tmp;
  SmallDisk disk(tmp.path() / "disk", "8m");
  ASSERT_TRUE(disk.mounted()) << "mount -t tmpfs failed";
  const fs::path db = tmp.path() / "disk" / "jobs.db", fill = tmp.path() / "disk" / "fill";
  testing::RunningServer server = testing::StartServer({"--workers", "1", "--db", db.string()});
  ASSERT_FALSE(server.address.empty());
  proto::JobInfo first, job;
  ASSERT_TRUE(Submit(server.address, DemoSpec(2, 3), &first).ok());
  ASSERT_TRUE(WaitFor(
      server.address, first.id(), 120,
      [](const proto::JobInfo& j) { return j.state() == proto::JOB_DONE; }, &job));
  const proto::JobSpec spec = DemoSpec(40, 5);
  ASSERT_TRUE(Submit(server.address, spec, &job).ok());
  const std::string id = job.id();
  ASSERT_TRUE(WaitFor(
      server.address, id, 120, [](const proto::JobInfo& j) { return j.done() >= 3; }, &job));
  disk.Fill(fill);
  // The next episode cannot be stored: the job pauses and says why; the server lives on.
  ASSERT_TRUE(WaitFor(
      server.address, id, 60,
      [](const proto::JobInfo& j) { return j.error().rfind("paused: ", 0) == 0; }, &job))
      << job.ShortDebugString();
  EXPECT_NE(job.error().find("--db " + db.string()), std::string::npos) << job.error();
  EXPECT_EQ(job.state(), proto::JOB_RUNNING);
  const int paused_at = job.done();
  EXPECT_LT(paused_at, 40) << "the job finished before the disk filled; the test proves nothing";
  proto::JobInfo refused;
  const grpc::Status s = Submit(server.address, DemoSpec(2, 9), &refused);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
  EXPECT_NE(s.error_message().find("--db " + db.string()), std::string::npos) << s.error_message();
  proto::JobReport old;
  EXPECT_TRUE(Report(server.address, first.id(), &old).ok());  // reads go on
  ASSERT_NO_FATAL_FAILURE(CheckRemoteRunRefused(server.address, db));
  std::this_thread::sleep_for(std::chrono::seconds(2));
  EXPECT_EQ(Listed(server.address, id).done(), paused_at);  // paused, not running on unstored
  // Space returns: the job resumes and finishes with the report of an uninterrupted run.
  fs::remove(fill);
  ASSERT_TRUE(WaitFor(
      server.address, id, 300, [](const proto::JobInfo& j) { return j.state() == proto::JOB_DONE; },
      &job))
      << job.ShortDebugString();
  EXPECT_EQ(job.error(), "");
  proto::JobReport resumed, fresh;
  ASSERT_TRUE(Report(server.address, id, &resumed).ok());
  ASSERT_NO_FATAL_FAILURE(FreshReport(spec, &fresh));
  EXPECT_EQ(resumed.json(), fresh.json());
  EXPECT_EQ(resumed.csv(), fresh.csv());
  // And all of it was stored: a restarted server reports the same from the file.
  server.process->Kill(SIGTERM);
  EXPECT_EQ(server.process->Wait(), 0);
  testing::RunningServer again = testing::StartServer({"--workers", "1", "--db", db.string()});
  proto::JobReport stored;
  ASSERT_TRUE(Report(again.address, id, &stored).ok());
  EXPECT_EQ(stored.json(), fresh.json());
  EXPECT_EQ(Listed(again.address, id).done(), 40);
}

}  // namespace
}  // namespace gnbench
