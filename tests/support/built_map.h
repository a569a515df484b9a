#pragma once
// An area's layers with the topological map the builder (server/area/topo_builder.h) makes of
// them, written to `dir` and read back through the bundle importer, as gnbench-maps topo does.
#include <fstream>
#include <string>

#include "server/area/bundle.h"
#include "server/area/topo_builder.h"
#include "tests/support/test_support.h"

namespace gnbench::testing {

inline Area BuiltArea(const std::string& yaml, const TempDir& dir,
                      const TopoBuildOptions& options = {}, TopoBuildStats* stats = nullptr) {
  Area area = LoadArea(yaml, GraphLoad::kSkip);
  const TopoBuildResult built = BuildTopoMap(area, options);
  const std::string file = (dir.path() / (area.name + "_graph_auto.json")).string();
  std::ofstream(file) << built.graph.dump();
  ReadGraphFile(area, file);
  if (stats) *stats = built.stats;
  return area;
}

}  // namespace gnbench::testing
