#pragma once
// A network against the fixture its export wrote (a fixed input and PyTorch's output).
#include <string>

namespace gnbench {

// max |C++ output - PyTorch output| / max |PyTorch output| of the network in `weights` on the
// input of `fixture`. Throws std::runtime_error for unreadable or mismatched files.
double FixtureParity(const std::string& weights, const std::string& fixture);

}  // namespace gnbench
