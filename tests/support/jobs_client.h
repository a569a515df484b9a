#pragma once
// The Benchmark service as the service tests call it: a stub, a random-task job spec, a submit,
// and the episodes a database holds.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <memory>
#include <string>

#include "proto/gnbench.grpc.pb.h"

namespace gnbench::testing {

inline std::unique_ptr<proto::Benchmark::Stub> Stub(const std::string& address) {
  return proto::Benchmark::NewStub(
      grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
}

// The expert on `count` seeded random tasks of `area`.
inline proto::JobSpec RandomSpec(const std::string& area, int count, unsigned seed) {
  proto::JobSpec s;
  s.add_areas(area);
  s.set_agent("expert");
  s.set_seed(seed);
  s.mutable_tasks()->mutable_random()->set_count(count);
  return s;
}

inline grpc::Status Submit(const std::string& address, const proto::JobSpec& spec,
                           proto::JobInfo* job) {
  grpc::ClientContext ctx;
  proto::SubmitRequest q;
  *q.mutable_spec() = spec;
  proto::SubmitResponse r;
  const grpc::Status s = Stub(address)->Submit(&ctx, q, &r);
  *job = r.job();
  return s;
}

// Episodes stored for `job` in the database file; fails the test when one is stored twice.
inline int CountEpisodes(const std::filesystem::path& db, const std::string& job) {
  sqlite3* h = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(h, "SELECT COUNT(*), COUNT(DISTINCT idx) FROM episodes WHERE job = ?", -1, &st,
                     nullptr);
  sqlite3_bind_text(st, 1, job.c_str(), -1, SQLITE_TRANSIENT);
  int n = -1;
  if (sqlite3_step(st) == SQLITE_ROW) {
    n = sqlite3_column_int(st, 0);
    EXPECT_EQ(n, sqlite3_column_int(st, 1)) << "an episode stored twice";
  }
  sqlite3_finalize(st);
  sqlite3_close(h);
  return n;
}

}  // namespace gnbench::testing
