#pragma once
// The files of an ensemble: networks of one architecture trained from different seeds or recipes,
// DIR/NAME.gnw (the first member), then DIR/NAME.2.gnw, DIR/NAME.3.gnw, ... while they exist.
#include <string>
#include <vector>

namespace gnbench {

// DIR/NAME.gnw (whether it exists or not: its loader names it when missing) and the further
// members in order. Throws std::runtime_error naming a member past a missing one (NAME.3.gnw
// without NAME.2.gnw), which would otherwise be left out silently.
std::vector<std::string> EnsembleMemberPaths(const std::string& dir, const std::string& name);

}  // namespace gnbench
