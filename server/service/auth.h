#pragma once
// Bearer tokens (--tokens FILE): one "NAME TOKEN" pair per line, '#' starts a comment. Without a
// token file every caller is "anonymous" and may do anything.
#include <grpcpp/grpcpp.h>

#include <map>
#include <string>

namespace gnbench {

class TokenTable {
 public:
  TokenTable() = default;  // open server
  // Throws std::invalid_argument naming the file and line for a malformed file.
  static TokenTable Load(const std::string& path);
  bool enabled() const { return enabled_; }
  // The caller's name from "authorization: Bearer TOKEN", or UNAUTHENTICATED naming what is wrong.
  grpc::Status Authenticate(const grpc::ServerContext& context, std::string* owner) const;
  // Whom a caller's quotas count against: its token's name, or without tokens (everyone is
  // "anonymous") its peer's address without the port ("peer ipv4:127.0.0.1").
  // Whether `name` is a token's name ("anonymous" on an open server).
  bool HasName(const std::string& name) const {
    if (!enabled_) return name == "anonymous";
    for (const auto& [token, n] : names_by_token_) {
      if (n == name) return true;
    }
    return false;
  }
  std::string QuotaKey(const grpc::ServerContext& context, const std::string& owner) const;

 private:
  bool enabled_ = false;
  std::map<std::string, std::string> names_by_token_;
};

}  // namespace gnbench
