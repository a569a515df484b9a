// gnbench-make-floor: procedural office floors (server/floorgen/floor.h).
//   gnbench-make-floor --seed S --out DIR [--tasks N]          one floor, floor_S.* in DIR
//   gnbench-make-floor --seeds A-B --out DIR [--tasks N]       floors A..B
//   gnbench-make-floor stats AREA_YAML... [--json]             the floors' statistics
// Exit codes: 0 success, 2 bad input (message on stderr).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "server/area/bundle.h"
#include "server/floorgen/floor.h"

namespace {
using namespace gnbench;

std::pair<uint64_t, uint64_t> ParseSeeds(const std::string& text) {
  const auto dash = text.find('-');
  try {
    if (dash == std::string::npos) return {std::stoull(text), std::stoull(text)};
    const uint64_t a = std::stoull(text.substr(0, dash)), b = std::stoull(text.substr(dash + 1));
    if (b < a) throw std::invalid_argument("");
    return {a, b};
  } catch (const std::exception&) {
    throw std::invalid_argument("--seeds: '" + text + "' is not A-B with A <= B");
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gnbench-make-floor: procedural office floors in the upstream bundle format"};
  uint64_t seed = 0;
  std::string seeds, out;
  FloorOptions options;
  auto* seed_opt = app.add_option("--seed", seed, "the floor's seed");
  auto* seeds_opt = app.add_option("--seeds", seeds, "A-B: floors A to B")->excludes(seed_opt);
  app.add_option("--out", out, "output folder");
  app.add_option("--tasks", options.tasks, "tasks per floor")->check(CLI::Range(0, 10000));
  std::vector<std::string> yamls;
  bool json = false;
  auto* stats = app.add_subcommand("stats", "statistics of floors or real areas, one row each");
  stats->add_option("AREA_YAML", yamls, "area_X.yaml or floor_S.yaml")->required();
  stats->add_flag("--json", json, "one JSON object per line");
  CLI11_PARSE(app, argc, argv);
  try {
    if (*stats) {
      if (!json) {
        std::printf(
            "| area | floor m2 | rooms | room m2 (median) | corridor share | corridor width m "
            "| doors | door width m | room furniture | corridor furniture | overhead |\n"
            "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
      }
      for (const std::string& y : yamls) {
        const FloorStats s = MeasureFloor(LoadArea(y, GraphLoad::kSkip));
        if (json) {
          std::printf("%s\n", nlohmann::json({{"area", s.area},
                                              {"floor_area_m2", s.floor_area_m2},
                                              {"rooms", s.rooms},
                                              {"room_area_median_m2", s.room_area_median_m2},
                                              {"corridor_share", s.corridor_share},
                                              {"corridor_width_m", s.corridor_width_m},
                                              {"doors", s.doors},
                                              {"door_width_median_m", s.door_width_median_m},
                                              {"room_furniture", s.room_furniture},
                                              {"corridor_furniture", s.corridor_furniture},
                                              {"overhead_clutter", s.overhead_clutter}})
                                  .dump()
                                  .c_str());
        } else {
          std::printf("| %s | %.0f | %d | %.1f | %.2f | %.2f | %d | %.2f | %.3f | %.3f | %.3f |\n",
                      s.area.c_str(), s.floor_area_m2, s.rooms, s.room_area_median_m2,
                      s.corridor_share, s.corridor_width_m, s.doors, s.door_width_median_m,
                      s.room_furniture, s.corridor_furniture, s.overhead_clutter);
        }
      }
      return 0;
    }
    if (out.empty()) throw std::invalid_argument("--out: required");
    if (!*seed_opt && !*seeds_opt) throw std::invalid_argument("--seed or --seeds: required");
    const auto [a, b] = *seeds_opt ? ParseSeeds(seeds) : std::make_pair(seed, seed);
    for (uint64_t s = a; s <= b; ++s) {
      const FloorResult r = MakeFloor(s, out, options);
      std::printf("wrote %s: %s, %d rooms, %d tasks\n", r.yaml_path.c_str(),
                  FloorLayoutName(r.layout), r.rooms, r.tasks);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gnbench-make-floor: %s\n", e.what());
    return 2;
  }
  return 0;
}
