#pragma once
// A network against the fixture its export wrote (a fixed input and PyTorch's output).
#include <string>

namespace gnbench {

// max |C++ output - PyTorch output| / max |PyTorch output| of the network in `weights` on the
// input of `fixture`. Throws std::runtime_error for unreadable or mismatched files.
double FixtureParity(const std::string& weights, const std::string& fixture);
// The same for a phasenet / behavrnn file (server/nn/sequence_net.h) over the fixture's frames.
double SequenceFixtureParity(const std::string& weights, const std::string& fixture);
// The same for a GLN file on the fixture's subgraph and stack, over its edge logits.
double GlnFixtureParity(const std::string& weights, const std::string& fixture);

}  // namespace gnbench
