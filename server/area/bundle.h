#pragma once
// Import of an upstream GraphNav map bundle: area_X.yaml and the png, mat and graph json it names.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "server/area/area.h"

namespace gnbench {

enum class GraphLoad {
  kRead,  // the graph json the yaml names (graph_filepath is required)
  kSkip,  // metric and semantic layers only, an empty TopoMap (graph_filepath may be absent)
};

// Loads and validates a bundle. Throws BundleError naming the file and the item on any defect.
Area LoadArea(const std::string& yaml_path, GraphLoad graph = GraphLoad::kRead);

// Replaces the area's topological map by the graph json at `graph_json` (node sizes 1.0), with
// the checks of LoadArea; rooms are linked to their nodes again.
// With kFromYaml the node_sizes of the area's yaml apply to the nodes they name.
enum class NodeSizes { kNone, kFromYaml };
void ReadGraphFile(Area& area, const std::string& graph_json, NodeSizes sizes = NodeSizes::kNone);
// The same from a graph in memory (the authors' json); errors name `label`.
void SetGraph(Area& area, const nlohmann::json& graph, const std::string& label);

// Writes a bundle yaml at `out_yaml` for the area's image and .mat and the graph `graph_json`
// (each named relative to the new yaml's folder), with the area's metadata and invalid_rooms.
// Throws BundleError naming `out_yaml` when it cannot be written.
void WriteAreaYaml(const Area& area, const std::string& out_yaml, const std::string& graph_json);

// The yaml of a bundle gnbench writes itself (the demo area, procedural floors): STEM.png and
// STEM.mat at 0.05 m per pixel, origin 0, the thresholds 0.65 and 0.196; graph_filepath when
// `graph_file` is given. Ends with a newline, so that keys may follow.
std::string GeneratedBundleYaml(const std::string& stem, const std::string& graph_file = "");

// The path of NAME.yaml in the first of `folders` that holds one. Throws std::invalid_argument
// "FLAG: unknown area 'NAME' (no NAME.yaml in any --maps folder)" when none does.
std::string FindAreaYaml(const std::vector<std::string>& folders, const std::string& name,
                         const std::string& flag);

// The bundle's files: the yaml and the picture, .mat and graph it names, sorted (what a digest of
// the area covers; the authors' tasks file beside it is not included).
std::vector<std::string> BundleFiles(const Area& area, const std::string& yaml_path);

}  // namespace gnbench
