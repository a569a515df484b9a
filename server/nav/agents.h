#pragma once
// The GraphNav stack's agents by name, for MakeAgent (server/eval/suite.h): gtl, graphnav,
// graphnav_pf, phasenet, behavrnn. Each network file is loaded once, when an agent that needs it
// is first made, and shared read-only by every agent made after.
#include <string>

namespace gnbench {

// The models directory: $GNBENCH_MODELS when set, else the repository's models/compact.
std::string DefaultModelsDir();
// Particles of graphnav_pf.
inline constexpr int kGraphNavParticles = 200;
void RegisterNavAgents();

}  // namespace gnbench
