#pragma once
// Bearer tokens (--tokens FILE): one "NAME TOKEN" pair per line, '#' starts a comment. Without a
// token file every caller is "anonymous" and may do anything.
#include <grpcpp/grpcpp.h>

#include <map>
#include <optional>
#include <string>

namespace gnbench {

// What a call says of its caller: its "authorization" metadata (absent: none sent) and its peer
// ("ipv4:127.0.0.1:54321"). Handlers take this rather than the gRPC ServerContext.
struct Caller {
  std::optional<std::string> authorization;
  std::string peer;
};
Caller CallerOf(const grpc::ServerContextBase& context);  // sync or callback

class TokenTable {
 public:
  TokenTable() = default;  // open server
  // Throws std::invalid_argument naming the file and line for a malformed file.
  // `flag`: the option that named the file, for messages.
  static TokenTable Load(const std::string& path, const std::string& flag = "--tokens");
  // Adds a token (the server's own Slurm workers' one); enables the table.
  void Add(const std::string& name, const std::string& token);
  // Tokens of `other` are refused here with PERMISSION_DENIED and `why` (users' tokens on the
  // worker service, workers' tokens on every other), even on an open server.
  void Refuse(const TokenTable& other, const std::string& why);
  // A token of this table that `other` also holds (they must not share one), or "".
  std::string SharedName(const TokenTable& other) const;
  bool enabled() const { return enabled_; }
  // The caller's name from "authorization: Bearer TOKEN", or UNAUTHENTICATED naming what is wrong.
  grpc::Status Authenticate(const Caller& caller, std::string* owner) const;
  grpc::Status Authenticate(const grpc::ServerContext& context, std::string* owner) const {
    return Authenticate(CallerOf(context), owner);
  }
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
  std::string QuotaKey(const Caller& caller, const std::string& owner) const;
  std::string QuotaKey(const grpc::ServerContext& context, const std::string& owner) const {
    return QuotaKey(CallerOf(context), owner);
  }

 private:
  bool enabled_ = false;
  std::map<std::string, std::string> names_by_token_;
  std::map<std::string, std::string> refused_;  // token -> why
};

}  // namespace gnbench
