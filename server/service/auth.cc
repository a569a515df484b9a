#include "server/service/auth.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace gnbench {
namespace {

// Compares without an early exit, so the time taken does not tell how much of a token matched.
bool SameSecret(const std::string& a, const std::string& b) {
  unsigned char diff = a.size() != b.size();
  for (size_t i = 0; i < a.size(); ++i)
    diff |= static_cast<unsigned char>(a[i] ^ b[i % (b.empty() ? 1 : b.size())]);
  return diff == 0 && !b.empty();
}

}  // namespace

TokenTable TokenTable::Load(const std::string& path, const std::string& flag) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(flag + ": cannot read " + path);
  TokenTable t;
  t.enabled_ = true;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    std::string name, token, extra;
    if (!(fields >> name)) continue;
    if (!(fields >> token) || (fields >> extra)) {
      throw std::invalid_argument(flag + " " + path + ": line " + std::to_string(n) +
                                  ": expected 'NAME TOKEN'");
    }
    if (token.size() < 8) {
      throw std::invalid_argument(flag + " " + path + ": line " + std::to_string(n) +
                                  ": token shorter than 8 characters");
    }
    if (t.names_by_token_.count(token)) {
      throw std::invalid_argument(flag + " " + path + ": line " + std::to_string(n) +
                                  ": token given twice");
    }
    t.names_by_token_[token] = name;
  }
  if (t.names_by_token_.empty()) throw std::invalid_argument(flag + " " + path + ": no tokens");
  return t;
}

void TokenTable::Add(const std::string& name, const std::string& token) {
  enabled_ = true;
  names_by_token_[token] = name;
}

void TokenTable::Refuse(const TokenTable& other, const std::string& why) {
  for (const auto& [token, name] : other.names_by_token_) refused_[token] = why;
}

std::string TokenTable::SharedName(const TokenTable& other) const {
  for (const auto& [token, name] : names_by_token_) {
    if (other.names_by_token_.count(token)) return name;
  }
  return "";
}

Caller CallerOf(const grpc::ServerContextBase& context) {
  Caller c;
  const auto& md = context.client_metadata();
  if (auto it = md.find("authorization"); it != md.end()) {
    c.authorization = std::string(it->second.data(), it->second.size());
  }
  c.peer = context.peer();
  return c;
}

grpc::Status TokenTable::Authenticate(const Caller& caller, std::string* owner) const {
  const std::optional<std::string>& it = caller.authorization;
  if (!refused_.empty() && it) {
    const std::string& value = *it;
    if (value.rfind("Bearer ", 0) == 0) {
      const std::string token = value.substr(7);
      for (const auto& [known, why] : refused_) {
        if (SameSecret(token, known)) return {grpc::StatusCode::PERMISSION_DENIED, why};
      }
    }
  }
  if (!enabled_) {
    *owner = "anonymous";
    return grpc::Status::OK;
  }
  if (!it) {
    return {grpc::StatusCode::UNAUTHENTICATED,
            "authorization: missing (send 'authorization: Bearer TOKEN')"};
  }
  const std::string& value = *it;
  const std::string prefix = "Bearer ";
  if (value.rfind(prefix, 0) != 0)
    return {grpc::StatusCode::UNAUTHENTICATED, "authorization: expected 'Bearer TOKEN'"};
  const std::string token = value.substr(prefix.size());
  for (const auto& [known, name] : names_by_token_) {
    if (SameSecret(token, known)) {
      *owner = name;
      return grpc::Status::OK;
    }
  }
  return {grpc::StatusCode::UNAUTHENTICATED, "authorization: unknown token"};
}

std::string TokenTable::QuotaKey(const Caller& caller, const std::string& owner) const {
  if (enabled_) return owner;
  std::string peer = caller.peer;  // "ipv4:127.0.0.1:54321", "ipv6:[::1]:54321"
  if (const size_t colon = peer.rfind(':'); colon != std::string::npos && colon > 5)
    peer.resize(colon);
  return "peer " + peer;
}

}  // namespace gnbench
