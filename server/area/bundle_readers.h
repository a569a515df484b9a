#pragma once
// The bundle reader's parts (internal to server/area): the yaml (bundle.cc), the .mat layers and
// rooms (bundle_mat.cc) and the graph json (bundle_graph.cc). Every check throws BundleError
// naming the file and the item, beside the field it checks (tests/area/area_bad_input_test.cc
// covers each).
#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>
#include <string>

#include "server/area/area.h"

namespace gnbench::bundle {

MapYaml ReadYaml(const std::string& file, YAML::Node& root, bool need_graph);

// Resolves a file named by the yaml relative to the yaml's folder. Absolute names are used as they
// are, as map_server does.
std::string Beside(const std::string& yaml, const std::string& name);

// The layers (walls, clutter, semantic map) and rooms of the .mat, checked against the png's size
// and the yaml's resolution.
void ReadMat(const std::string& file, Area& area, double yaml_resolution);

// The graph json's nodes and edges into area.topo; node_sizes from the yaml.
void ReadGraph(const std::string& file, const YAML::Node& yaml, const std::string& yaml_file,
               Area& area);
// The same from a parsed graph; errors name `file`.
void ReadGraphJson(const nlohmann::json& graph, const std::string& file, const YAML::Node& yaml,
                   const std::string& yaml_file, Area& area);

// The graph's nodes named as rooms become those rooms' nodes.
void LinkRoomsAndNodes(Area& area);

}  // namespace gnbench::bundle
