#pragma once
// A shard: the I-th of N parts of a list (tasks of gnbench-eval, trajectories of gnbench-dataset),
// by position: part I is positions [I*n/N, (I+1)*n/N), so any N splits the same list and the
// parts of one N cover it exactly once. Each item keeps the seed of its own position or task id,
// so a merged run is the same as one unsharded run.
#include <stdexcept>
#include <string>
#include <utility>

namespace gnbench {

struct Shard {
  int index = 0;
  int count = 1;

  // Empty, or what is wrong.
  std::string Validate() const {
    if (count < 1 || count > 100000) return "--shard: N must be 1 to 100000";
    if (index < 0 || index >= count) return "--shard: I must be 0 to N-1";
    return "";
  }
  // [first, last) of a list of n.
  std::pair<int, int> Range(int n) const {
    const long long nn = n;
    return {static_cast<int>(nn * index / count), static_cast<int>(nn * (index + 1) / count)};
  }
  // "I/N" (as Slurm's $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT); throws
  // std::invalid_argument naming `field`.
  static Shard Parse(const std::string& text, const std::string& field = "--shard") {
    Shard s;
    const size_t slash = text.find('/');
    size_t used_i = 0, used_n = 0;
    try {
      if (slash == std::string::npos) throw std::invalid_argument("");
      s.index = std::stoi(text.substr(0, slash), &used_i);
      s.count = std::stoi(text.substr(slash + 1), &used_n);
    } catch (const std::exception&) {
      throw std::invalid_argument(field + ": expected I/N (e.g. 0/4), got '" + text + "'");
    }
    if (used_i != slash || used_n != text.size() - slash - 1)
      throw std::invalid_argument(field + ": expected I/N (e.g. 0/4), got '" + text + "'");
    if (const std::string e = s.Validate(); !e.empty())
      throw std::invalid_argument(e + ", got '" + text + "'");
    return s;
  }
};

}  // namespace gnbench
