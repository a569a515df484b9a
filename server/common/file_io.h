#pragma once
// Reading a whole file, written once.
#include <string>

namespace gnbench {

// The file's bytes. Throws std::invalid_argument "WHAT: cannot read PATH" (or "cannot read PATH"
// when `what` is empty), where WHAT names the flag, field or file that named the path.
std::string ReadFile(const std::string& path, const std::string& what = "");

}  // namespace gnbench
