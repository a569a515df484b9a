#pragma once
// What the leaderboard's process-level tests share: a client of a real server's Leaderboard and
// Benchmark services (Board), hidden copies of the demo bundle, and the fixture that starts
// gnbench-server on a fresh database.
#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "proto/gnbench.grpc.pb.h"
#include "tests/support/test_support.h"

namespace gnbench::leaderboard_testing {

namespace fs = std::filesystem;
using grpc::StatusCode;

// A message's bytes with its maps in key order (plain serialization orders maps at random).
inline std::string Bytes(const google::protobuf::Message& m) {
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

inline const proto::SuiteSplit* FindSplit(const proto::ListSuitesResponse& r,
                                          const std::string& suite, const std::string& split) {
  for (const auto& s : r.suites()) {
    for (const auto& p : s.splits()) {
      if (s.name() == suite && p.name() == split) return &p;
    }
  }
  return nullptr;
}

// The operator's hidden areas: the demo bundle as "vault" (no task file: secret random tasks) and
// as "annex" (with the demo's authors' tasks).
inline fs::path MakeHiddenMaps(const fs::path& root) {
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

}  // namespace gnbench::leaderboard_testing
