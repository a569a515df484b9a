#pragma once
// Running a task list with an agent over K workers, deterministically.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "server/eval/agent.h"
#include "server/eval/episode.h"

namespace gnbench {

// Agents by name: "expert" here, and those other modules register (server/nav: "gtl", with
// RegisterNavAgents()). Throws std::invalid_argument for an unknown name.
std::unique_ptr<Agent> MakeAgent(const std::string& name);
std::vector<std::string> AgentNames();
using AgentFactory = std::function<std::unique_ptr<Agent>()>;
void RegisterAgent(const std::string& name, AgentFactory factory);

struct SuiteOptions {
  int workers = 1;
  unsigned seed = 0;
  RunnerOptions runner;
  // Called after each finished episode (from worker threads, serialised): done, total.
  std::function<void(int, int, const EpisodeRecord&)> progress;
};

// Runs every task; the records come back in task order, each episode seeded by (seed, task id),
// so the records do not depend on the number of workers.
std::vector<EpisodeRecord> RunSuite(const Area& area, std::shared_ptr<const CompiledScene> scene,
                                    const std::vector<NavTask>& tasks, const std::string& agent,
                                    const SuiteOptions& options);

}  // namespace gnbench
