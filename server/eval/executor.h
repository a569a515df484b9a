#pragma once
// The one episode executor: every path that runs an episode (gnbench-eval, the server's job
// workers, remote runs, dataset generation, the benchmarks) calls EpisodeExecutor::Run with
// (area, task, agent, seed, options) and gets the episode's record. At 5 Hz it renders, asks the
// agent, steps the simulation, annotates and judges, handing the agent only what it declared it
// needs: Run drives the named stages of a SteppedEpisode (server/eval/stepped_episode.h), which a
// caller without an Agent object drives the same way. RunSuite runs a task list over K workers,
// each with an executor of its own.
#include <algorithm>
#include <functional>
#include <list>
#include <memory>
#include <string>
#include <vector>

#include "server/eval/agent.h"
#include "server/eval/annotator.h"
#include "server/eval/episode.h"
#include "server/sim/depth_renderer.h"
#include "server/sim/sim.h"

namespace gnbench {

// The seed of the episode of task `task_id` in a run seeded `run_seed`: what the agent draws its
// random numbers from (EpisodeContext::seed). Defined once, so that a task's episode is the same
// whichever program, worker or order runs it.
unsigned EpisodeSeed(unsigned run_seed, int task_id);

// An area as the executor runs it: the bundle and its compiled scene (shared read-only).
struct AreaScene {
  const Area* area = nullptr;
  std::shared_ptr<const CompiledScene> scene;
};

// One per worker thread: it owns the simulation, the annotator and the renderers of the areas it
// ran last (at most `cached_areas`; the least recently used is dropped), so a worker that runs
// many episodes of an area builds them once.
class EpisodeExecutor {
 public:
  explicit EpisodeExecutor(size_t cached_areas = 4);
  ~EpisodeExecutor();
  EpisodeRecord Run(const AreaScene& where, const NavTask& task, Agent& agent, unsigned seed,
                    const EpisodeOptions& options);

 private:
  friend class SteppedEpisode;
  struct AreaState;
  AreaState& StateFor(const AreaScene& where);
  size_t cached_areas_;
  std::list<std::unique_ptr<AreaState>> states_;  // most recently used first
};

// An agent for each worker (RunSuite calls it once per worker thread).
using MakeAgentFn = std::function<std::unique_ptr<Agent>()>;

struct SuiteOptions {
  int workers = 1;
  unsigned seed = 0;
  EpisodeOptions episode;
  // Called after each finished episode (from worker threads, serialised): done, total.
  std::function<void(int, int, const EpisodeRecord&)> progress;
};

// Runs every task; the records come back in task order, each episode seeded by
// EpisodeSeed(seed, task id), so the records do not depend on the number of workers.
std::vector<EpisodeRecord> RunSuite(const AreaScene& where, const std::vector<NavTask>& tasks,
                                    const MakeAgentFn& make_agent, const SuiteOptions& options);

}  // namespace gnbench
