#include "server/leaderboard/procgen.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "server/floorgen/floor.h"

namespace gnbench {
namespace fs = std::filesystem;

std::vector<uint64_t> ProcgenSeeds(const Suite& suite, const SuiteSplit& split,
                                   const std::string& secret) {
  std::vector<uint64_t> seeds;
  if (!split.procgen) return seeds;
  for (int i = 0; i < split.procgen->floors; ++i) {
    if (!split.hidden) {
      seeds.push_back(split.procgen->first_seed + static_cast<uint64_t>(i));
    } else {
      const std::string h =
          Sha256Hex({"procgen floor", secret, suite.name, split.name, std::to_string(i)});
      seeds.push_back(std::stoull(h.substr(0, 16), nullptr, 16));
    }
  }
  return seeds;
}

std::string ProcgenAreaName(const Suite& suite, const SuiteSplit& split, uint64_t seed, int index) {
  if (!split.hidden) return "floor_" + std::to_string(seed);
  char n[16];
  std::snprintf(n, sizeof n, "%03d", index + 1);
  return suite.name + "_" + split.name + "_" + n;
}

ProcgenFloors WriteProcgenFloors(const Suite& suite, const SuiteSplit& split,
                                 const std::string& secret, const std::string& root,
                                 const std::function<void(const std::string&)>& progress) {
  if (!split.procgen) throw std::invalid_argument(suite.name + "/" + split.name + ": no procgen");
  ProcgenFloors out;
  out.folder = (fs::path(root) / suite.name / split.name).string();
  const std::vector<uint64_t> seeds = ProcgenSeeds(suite, split, secret);
  // What the set was written for: its seeds (a hash: the secret's draws stay unreadable), names
  // and tasks per floor, and by which generator (an older one's floors for the same seeds differ).
  std::vector<std::string> key_parts = {"procgen set", std::to_string(split.procgen->tasks)};
  for (size_t i = 0; i < seeds.size(); ++i) {
    out.areas.push_back(ProcgenAreaName(suite, split, seeds[i], static_cast<int>(i)));
    key_parts.push_back(std::to_string(seeds[i]));
    key_parts.push_back(out.areas.back());
  }
  const std::string key = Sha256Hex(key_parts);
  const fs::path manifest = fs::path(out.folder) / "procgen.json";
  if (fs::exists(manifest)) {
    std::ifstream in(manifest);
    const nlohmann::json m = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    bool whole =
        m.is_object() && m.value("key", "") == key && m.value("generator", 0) == kFloorGenerator;
    for (const std::string& a : out.areas)
      whole = whole && fs::exists(fs::path(out.folder) / (a + ".yaml"));
    if (whole) return out;
  }
  const fs::path fresh = out.folder + ".writing";
  std::error_code ec;
  fs::remove_all(fresh, ec);
  fs::create_directories(fresh);
  for (size_t i = 0; i < seeds.size(); ++i) {
    FloorOptions o;
    o.tasks = split.procgen->tasks;
    o.name = out.areas[i];
    MakeFloor(seeds[i], fresh.string(), o);
    if (progress && ((i + 1) % 10 == 0 || i + 1 == seeds.size())) {
      progress(suite.name + "/" + split.name + ": " + std::to_string(i + 1) + " of " +
               std::to_string(seeds.size()) + " floors written");
    }
  }
  {
    nlohmann::ordered_json m;
    m["suite"] = suite.name;
    m["split"] = split.name;
    m["floors"] = split.procgen->floors;
    m["tasks"] = split.procgen->tasks;
    m["generator"] = kFloorGenerator;
    m["key"] = key;
    std::ofstream f(fresh / "procgen.json");
    f << m.dump(1) << "\n";
    if (!f) throw std::runtime_error((fresh / "procgen.json").string() + ": cannot write the file");
  }
  fs::remove_all(out.folder, ec);
  if (ec) throw std::runtime_error(out.folder + ": cannot replace it: " + ec.message());
  fs::rename(fresh, out.folder, ec);
  if (ec) throw std::runtime_error(out.folder + ": cannot move the new floors in: " + ec.message());
  out.written = true;
  return out;
}

}  // namespace gnbench
