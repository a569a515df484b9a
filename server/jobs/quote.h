#pragma once
// How an error message quotes a client's input: at most 100 characters of it, non-printable bytes
// escaped, and the full length when it was cut, so that a 1 MB name never comes back whole (its
// echo once overflowed gRPC's metadata limit and hid the real INVALID_ARGUMENT).
#include <cstdio>
#include <string>
#include <string_view>

namespace gnbench {

inline std::string Quote(std::string_view s, size_t max_chars = 100) {
  std::string out = "'";
  for (size_t i = 0; i < s.size() && i < max_chars; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c < 0x7f && c != '\'' && c != '\\') {
      out += static_cast<char>(c);
    } else {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", c);
      out += b;
    }
  }
  out += "'";
  if (s.size() > max_chars) out += "... (" + std::to_string(s.size()) + " bytes)";
  return out;
}

}  // namespace gnbench
