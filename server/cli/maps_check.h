#pragma once
// gnbench-maps check and the topo builder's repair loop: the subcommands' bodies.
#include <nlohmann/json.hpp>
#include <string>

#include "server/area/area.h"
#include "server/mapcheck/map_repair.h"

namespace gnbench {

struct CheckFlags {
  std::string yaml;
  std::string pictures;  // a folder for a picture per problem, or empty
  bool json = false;
  int starts_per_room = 3;
  int threads = 0;  // the check's search threads; 0: one per core
};

// Prints the check of the bundle's map; 0 when it passes, 1 when it finds problems.
int RunMapCheck(const CheckFlags& flags);

// How the builder's repair runs (gnbench-maps topo and repair).
struct RepairSettings {
  bool robust = true;                // the check asks for paths with the expert's margins
  bool allow_transit = false;        // plans may pass through rooms (--transit)
  KeepRule keep = KeepRule::kFewer;  // when an edit is kept (map_repair.h)
  int threads = 0;                   // the check's search threads; 0: one per core
};

// `settings` with the check and keep rule of a --repair mode: robust, strict, passing (robust,
// with their keep rules) or plain.
RepairSettings WithMode(RepairSettings settings, const std::string& mode);

struct RepairFlags {
  std::string yaml, graph_out, yaml_out;
  std::string mode = "robust";  // robust, strict, passing or plain
  bool transit = false;
  int threads = 0;
};

// The number of threads `threads` asks for: itself, or one per core when 0.
int CheckThreads(int threads);

// gnbench-maps repair: the bundle's own map checked and repaired, written to graph_out (and a
// bundle yaml for it when yaml_out is set). 0 when the repaired map passes, 1 when problems are
// left.
int RunMapRepair(const RepairFlags& flags);

// The builder's repair of a built graph on `area` (its png and .mat): prints the check before and
// after and each edit, returns the repaired graph; `passes` (when given) says whether the check
// of the repaired map passes.
nlohmann::json RepairBuiltGraph(const Area& area, const nlohmann::json& graph,
                                const RepairSettings& settings, bool* passes = nullptr);

}  // namespace gnbench
