#pragma once
// The client's connection to gnbench-server and what every command shares: the token, deadlines,
// how a failed call is told, and where output goes.
#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

namespace CLI {
class App;
}

namespace gnbench::client {

struct Connection {
  std::shared_ptr<grpc::Channel> channel;
  std::string token;  // GNBENCH_TOKEN
  // A deadline of `seconds` (0: none) and the token.
  void Prepare(grpc::ClientContext& ctx, int seconds) const;
};

// The flags before the command: --server, --wait, --tls-ca.
struct ConnectionFlags {
  std::string server, tls_ca;
  double wait_s = 0;
  void Add(CLI::App& app);
  // Connects (waiting up to --wait); 0, or 3 when no server answered in time.
  int Open(Connection* c) const;
};

// One line on stderr; 3 when the server could not be reached, else 2.
int Fail(const grpc::Status& s);
// To the file, or standard output for "" and "-". Throws std::runtime_error naming -o.
void WriteOut(const std::string& path, const std::string& text);

}  // namespace gnbench::client
