#pragma once
// The floors of a suite's procgen splits (SuiteSplit::procgen): each floor a bundle in the
// upstream format written by server/floorgen with the split's number of tasks. A public split's
// seeds are given by the suite (first_seed on), so participants can write the same floors with
// gnbench-make-floor; a hidden split's are drawn from the server's secret and its floors named by
// their index, so nothing a participant sees gives a seed. docs/leaderboard.md, "Procgen splits".
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "server/leaderboard/suite.h"

namespace gnbench {

// The split's seeds, in order: first_seed + i when public; when hidden, the first 16 hex digits of
// Sha256Hex({"procgen floor", secret, suite, split, i}) for i = 0 .. floors - 1.
std::vector<uint64_t> ProcgenSeeds(const Suite& suite, const SuiteSplit& split,
                                   const std::string& secret);

// The floor's area name: floor_<seed> when public, SUITE_SPLIT_NNN (from 001) when hidden.
std::string ProcgenAreaName(const Suite& suite, const SuiteSplit& split, uint64_t seed, int index);

struct ProcgenFloors {
  std::string folder;              // root/SUITE/SPLIT
  std::vector<std::string> areas;  // the floors' names, in seed order
  bool written = false;            // false: the folder already held them
};

// Writes the split's floors into root/SUITE/SPLIT, or keeps those already there when its
// manifest (procgen.json) was written for the same seeds, names and tasks. A new set is written
// beside it and moved in place once whole, so an interrupted start leaves the old set or none.
// `progress` is told of every tenth floor written. Throws std::runtime_error naming the file that
// cannot be written.
ProcgenFloors WriteProcgenFloors(const Suite& suite, const SuiteSplit& split,
                                 const std::string& secret, const std::string& root,
                                 const std::function<void(const std::string&)>& progress = {});

}  // namespace gnbench
