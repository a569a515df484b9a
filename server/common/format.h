#pragma once
// Numbers as text, written once: printf's formats into a std::string.
#include <string>

namespace gnbench {

// printf's `format` with its arguments, as a string of any length.
std::string Format(const char* format, ...) __attribute__((format(printf, 1, 2)));
// 100 * fraction with one decimal ("12.5"), the project's percentages.
std::string PercentOf(double fraction);

}  // namespace gnbench
