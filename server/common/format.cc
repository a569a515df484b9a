#include "server/common/format.h"

#include <cstdarg>
#include <cstdio>

namespace gnbench {

std::string Format(const char* format, ...) {
  va_list args;
  va_start(args, format);
  va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  std::string out(n > 0 ? static_cast<size_t>(n) : 0, '\0');
  if (n > 0) std::vsnprintf(out.data(), out.size() + 1, format, again);
  va_end(again);
  return out;
}

std::string PercentOf(double fraction) { return Format("%.1f", 100.0 * fraction); }

}  // namespace gnbench
