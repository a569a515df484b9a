#pragma once
// Import of an upstream GraphNav map bundle: area_X.yaml and the png, mat and graph json it names.
#include <string>
#include <vector>

#include "server/area/area.h"

namespace gnbench {

// Loads and validates a bundle. Throws BundleError naming the file and the item on any defect.
Area LoadArea(const std::string& yaml_path);

// The path of NAME.yaml in the first of `folders` that holds one. Throws std::invalid_argument
// "FLAG: unknown area 'NAME' (no NAME.yaml in any --maps folder)" when none does.
std::string FindAreaYaml(const std::vector<std::string>& folders, const std::string& name,
                         const std::string& flag);

// The bundle's files: the yaml and the picture, .mat and graph it names, sorted (what a digest of
// the area covers; the authors' tasks file beside it is not included).
std::vector<std::string> BundleFiles(const Area& area, const std::string& yaml_path);

}  // namespace gnbench
