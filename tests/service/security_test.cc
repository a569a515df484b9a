// Tokens and TLS on a real server: calls that start or stop work need a Bearer token, a job is
// its owner's to cancel, read calls stay open; TLS with a certificate made by openssl.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <fstream>

#include "proto/gnbench.grpc.pb.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

namespace fs = std::filesystem;

std::string Gnbench(const std::string& env, const std::string& address, const std::string& args,
                    int* rc, bool merge = true) {
  const auto r = testing::RunCommand(
      env + " " + (testing::BinaryDir() / "gnbench").string() + " --server " + address + " " + args,
      merge);
  *rc = r.exit_code;
  return r.output;
}

std::string Trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

TEST(Security, TokensGateWorkAndOnlyTheOwnerCancels) {
  testing::TempDir tmp;
  const fs::path tokens = tmp.path() / "tokens";
  std::ofstream(tokens) << "# name token\nalice alice-secret-1\nbob   bob-secret-22\n";
  testing::RunningServer server =
      testing::StartServer({"--workers", "1", "--tokens", tokens.string()});
  ASSERT_FALSE(server.address.empty());
  int rc = -1;
  // No token, a wrong token: UNAUTHENTICATED.
  std::string out =
      Gnbench("env -u GNBENCH_TOKEN", server.address, "submit --area demo --tasks random:200", &rc);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(out.find("UNAUTHENTICATED: authorization: missing"), std::string::npos) << out;
  out = Gnbench("GNBENCH_TOKEN=alice-secret-2", server.address,
                "submit --area demo --tasks random:200", &rc);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(out.find("UNAUTHENTICATED: authorization: unknown token"), std::string::npos) << out;
  {  // Not a Bearer header at all.
    auto stub = proto::Benchmark::NewStub(
        grpc::CreateChannel(server.address, grpc::InsecureChannelCredentials()));
    grpc::ClientContext ctx;
    ctx.AddMetadata("authorization", "Basic YWxpY2U6eA==");
    proto::SubmitRequest q;
    proto::SubmitResponse r;
    const grpc::Status s = stub->Submit(&ctx, q, &r);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAUTHENTICATED);
    EXPECT_EQ(s.error_message(), "authorization: expected 'Bearer TOKEN'");
  }
  // Alice's job is alice's.
  const std::string job = Trim(Gnbench("GNBENCH_TOKEN=alice-secret-1", server.address,
                                       "submit --area demo --tasks random:200", &rc, false));
  ASSERT_EQ(rc, 0) << job;
  out = Gnbench("env -u GNBENCH_TOKEN", server.address, "jobs", &rc);  // reading needs no token
  EXPECT_EQ(rc, 0);
  EXPECT_NE(out.find(job + " alice"), std::string::npos) << out;
  out = Gnbench("GNBENCH_TOKEN=bob-secret-22", server.address, "cancel " + job, &rc);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(out.find("PERMISSION_DENIED: job: " + job + " belongs to alice, not bob"),
            std::string::npos)
      << out;
  out = Gnbench("env -u GNBENCH_TOKEN", server.address, "cancel " + job, &rc);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(out.find("UNAUTHENTICATED"), std::string::npos) << out;
  out = Gnbench("GNBENCH_TOKEN=alice-secret-1", server.address, "cancel " + job, &rc);
  EXPECT_EQ(rc, 0) << out;
  // Remote runs need a token too.
  {
    auto stub = proto::RemoteAgent::NewStub(
        grpc::CreateChannel(server.address, grpc::InsecureChannelCredentials()));
    grpc::ClientContext ctx;
    auto stream = stub->Run(&ctx);
    proto::AgentMessage m;
    m.mutable_start()->mutable_spec()->add_areas("demo");
    stream->Write(m);
    stream->WritesDone();
    proto::ServerMessage r;
    EXPECT_FALSE(stream->Read(&r));
    EXPECT_EQ(stream->Finish().error_code(), grpc::StatusCode::UNAUTHENTICATED);
  }
}

TEST(Security, AMalformedTokenFileStopsTheServerWithTheLine) {
  testing::TempDir tmp;
  const fs::path tokens = tmp.path() / "tokens";
  std::ofstream(tokens) << "alice alice-secret-1\nbob\n";
  const auto r = testing::RunCommand((testing::BinaryDir() / "gnbench-server").string() +
                                     " --port 0 --tokens " + tokens.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--tokens " + tokens.string() + ": line 2: expected 'NAME TOKEN'"),
            std::string::npos)
      << r.output;
}

TEST(Security, ServesTlsWithTheGivenCertificate) {
  testing::TempDir tmp;
  const fs::path key = tmp.path() / "key.pem", cert = tmp.path() / "cert.pem";
  const auto made = testing::RunCommand(
      "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost "
      "-addext subjectAltName=DNS:localhost,IP:127.0.0.1 -keyout " +
      key.string() + " -out " + cert.string());
  ASSERT_EQ(made.exit_code, 0) << made.output;
  testing::RunningServer server = testing::StartServer(
      {"--workers", "1", "--tls-cert", cert.string(), "--tls-key", key.string()});
  ASSERT_FALSE(server.address.empty());
  int rc = -1;
  std::string out = Gnbench("", server.address, "--tls-ca " + cert.string() + " areas", &rc);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("demo"), std::string::npos) << out;
  out = Gnbench("", server.address,
                "--tls-ca " + cert.string() + " run --area demo --tasks random:2 --min-success 1",
                &rc);
  EXPECT_EQ(rc, 0) << out;
  // Plaintext against a TLS port does not get through.
  out = Gnbench("", server.address, "areas", &rc);
  EXPECT_EQ(rc, 3) << out;
}

// Reads are open by default (above: "reading needs no token"); with --private-reads they need a
// token and show only the caller's own jobs: no other owner's names, reports or traces.
TEST(Security, PrivateReadsShowOnlyTheCallersJobs) {
  testing::TempDir tmp;
  const fs::path tokens = tmp.path() / "tokens";
  std::ofstream(tokens) << "alice alice-secret-1\nbob bob-secret-22\n";
  {
    const auto r = testing::RunCommand((testing::BinaryDir() / "gnbench-server").string() +
                                       " --port 0 --private-reads");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("--private-reads needs --tokens"), std::string::npos) << r.output;
  }
  testing::RunningServer server =
      testing::StartServer({"--workers", "1", "--tokens", tokens.string(), "--private-reads"});
  ASSERT_FALSE(server.address.empty());
  int rc = -1;
  const std::string job = Trim(Gnbench("GNBENCH_TOKEN=alice-secret-1", server.address,
                                       "submit --area demo --tasks random:2", &rc, false));
  ASSERT_EQ(rc, 0) << job;
  std::string out = Gnbench("GNBENCH_TOKEN=alice-secret-1", server.address, "watch " + job, &rc);
  EXPECT_EQ(rc, 0) << out;
  out = Gnbench("GNBENCH_TOKEN=alice-secret-1", server.address, "jobs", &rc);
  EXPECT_NE(out.find(job + " alice"), std::string::npos) << out;
  EXPECT_EQ(Gnbench("GNBENCH_TOKEN=alice-secret-1", server.address, "report " + job, &rc)
                .find("PERMISSION_DENIED"),
            std::string::npos);
  EXPECT_EQ(rc, 0);
  // Bob sees none of it.
  out = Gnbench("GNBENCH_TOKEN=bob-secret-22", server.address, "jobs", &rc);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_EQ(out.find("alice"), std::string::npos) << out;
  for (const std::string& cmd : {"report " + job, "watch " + job}) {
    out = Gnbench("GNBENCH_TOKEN=bob-secret-22", server.address, cmd, &rc);
    EXPECT_EQ(rc, 2) << cmd;
    EXPECT_NE(out.find("PERMISSION_DENIED: job: " + job + " is not bob's"), std::string::npos)
        << cmd << ": " << out;
  }
  out = Gnbench("GNBENCH_TOKEN=bob-secret-22", server.address, "jobs --owner alice", &rc);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("PERMISSION_DENIED: owner: bob may list only their own jobs"),
            std::string::npos)
      << out;
  // And without a token, nothing.
  out = Gnbench("env -u GNBENCH_TOKEN", server.address, "jobs", &rc);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(out.find("UNAUTHENTICATED: authorization: missing"), std::string::npos) << out;
}

}  // namespace
}  // namespace gnbench
