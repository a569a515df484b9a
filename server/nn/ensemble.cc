#include "server/nn/ensemble.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace gnbench {

std::vector<std::string> EnsembleMemberPaths(const std::string& dir, const std::string& name) {
  std::vector<std::string> paths{dir + "/" + name + ".gnw"};
  while (true) {
    const std::string next = dir + "/" + name + "." + std::to_string(paths.size() + 1) + ".gnw";
    if (!std::filesystem::exists(next)) break;
    paths.push_back(next);
  }
  std::error_code ec;
  const std::string pre = name + ".";
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    if (f.size() <= pre.size() + 4 || f.compare(0, pre.size(), pre) != 0 ||
        f.compare(f.size() - 4, 4, ".gnw") != 0)
      continue;
    const std::string k = f.substr(pre.size(), f.size() - pre.size() - 4);
    if (k.empty() || k.size() > 6 ||
        !std::all_of(k.begin(), k.end(), [](char c) { return c >= '0' && c <= '9'; }))
      continue;
    if (std::stoi(k) > static_cast<int>(paths.size())) {
      throw std::runtime_error(dir + "/" + f + ": ensemble member " + k + " without member " +
                               std::to_string(paths.size() + 1) + " (" + dir + "/" + name + "." +
                               std::to_string(paths.size() + 1) + ".gnw)");
    }
  }
  return paths;
}

}  // namespace gnbench
