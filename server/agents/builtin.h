#pragma once
// The agents gnbench ships, in one registry: the expert (server/expert) and the GraphNav stack's
// agents (server/nav): gtl, graphnav, graphnav_pf, phasenet, behavrnn. Their networks come from the
// AgentSpec's models folder, each folder's files read once and shared by every agent made from it.
#include <string>

#include "server/agents/registry.h"

namespace gnbench {

// Particles of graphnav_pf (its option "particles" changes it).
inline constexpr int kGraphNavParticles = 200;

// The registry of the built-in agents, their networks from `models_dir` unless a spec names
// another folder.
AgentRegistry BuiltinAgents(const std::string& models_dir);

// The default of every program's --models: $GNBENCH_MODELS when set, else the repository's
// models/compact.
std::string DefaultModelsDir();

}  // namespace gnbench
