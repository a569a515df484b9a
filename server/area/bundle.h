#pragma once
// Import of an upstream GraphNav map bundle: area_X.yaml and the png, mat and graph json it names.
#include <string>

#include "server/area/area.h"

namespace gnbench {

// Loads and validates a bundle. Throws BundleError naming the file and the item on any defect.
Area LoadArea(const std::string& yaml_path);

}  // namespace gnbench
