#include "client/connection.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include "client/formatting.h"
#include "server/common/file_io.h"

namespace gnbench::client {

void Connection::Prepare(grpc::ClientContext& ctx, int seconds) const {
  if (seconds > 0)
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(seconds));
  if (!token.empty()) ctx.AddMetadata("authorization", "Bearer " + token);
}

void ConnectionFlags::Add(CLI::App& app) {
  const char* server_env = std::getenv("GNBENCH_SERVER");
  server = server_env && *server_env ? server_env : "127.0.0.1:50051";
  app.add_option("--server", server,
                 "HOST:PORT of gnbench-server (default: $GNBENCH_SERVER, else 127.0.0.1:50051)");
  app.add_option("--wait", wait_s,
                 "wait up to this many seconds for the server to come up (default: fail at once)")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--tls-ca", tls_ca, "PEM certificate(s) to trust: connect with TLS");
}

int ConnectionFlags::Open(Connection* c) const {
  std::shared_ptr<grpc::ChannelCredentials> creds = grpc::InsecureChannelCredentials();
  if (!tls_ca.empty()) {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = ReadFile(tls_ca, "--tls-ca");
    creds = grpc::SslCredentials(ssl);
  }
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(256 << 20);
  c->channel = grpc::CreateCustomChannel(server, creds, args);
  if (wait_s > 0 && !c->channel->WaitForConnected(
                        std::chrono::system_clock::now() +
                        std::chrono::milliseconds(static_cast<int64_t>(wait_s * 1000)))) {
    std::fprintf(stderr, "gnbench: UNAVAILABLE: no server at %s after waiting %g s\n",
                 server.c_str(), wait_s);
    return 3;
  }
  return 0;
}

int Fail(const grpc::Status& s) {
  std::fprintf(stderr, "gnbench: %s\n", StatusLine(s).c_str());
  return s.error_code() == grpc::StatusCode::UNAVAILABLE ? 3 : 2;
}

void WriteOut(const std::string& path, const std::string& text) {
  if (path.empty() || path == "-") {
    std::fwrite(text.data(), 1, text.size(), stdout);
    return;
  }
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("-o: cannot write " + path);
}

}  // namespace gnbench::client
