#include "server/eval/executor.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "server/eval/area_state.h"
#include "server/eval/stepped_episode.h"

namespace gnbench {

unsigned EpisodeSeed(unsigned run_seed, int task_id) {
  return run_seed * 1000003u + static_cast<unsigned>(task_id);
}

EpisodeExecutor::EpisodeExecutor(size_t cached_areas)
    : cached_areas_(std::max<size_t>(1, cached_areas)) {}
EpisodeExecutor::~EpisodeExecutor() = default;

EpisodeExecutor::AreaState& EpisodeExecutor::StateFor(const AreaScene& where) {
  for (auto it = states_.begin(); it != states_.end(); ++it) {
    if ((*it)->where.area == where.area && (*it)->where.scene == where.scene) {
      states_.splice(states_.begin(), states_, it);
      return *states_.front();
    }
  }
  states_.push_front(std::make_unique<AreaState>(where));
  if (states_.size() > cached_areas_) states_.pop_back();
  return *states_.front();
}

// The stages of one episode, driven with an agent (server/eval/stepped_episode.h).
EpisodeRecord EpisodeExecutor::Run(const AreaScene& where, const NavTask& task, Agent& agent,
                                   unsigned seed, const EpisodeOptions& options) {
  SteppedEpisode episode(*this, where, task, agent.needs(), agent.name(), seed, options);
  using Clock = std::chrono::steady_clock;
  auto since = [](Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  };
  if (!episode.done()) {
    const auto t = Clock::now();
    agent.Reset(episode.context());
    episode.AddAgentTime(since(t));
    std::optional<bool> consistent_path;
    if (const auto* f = dynamic_cast<const PlanFeasibility*>(&agent)) {
      consistent_path = f->consistent_path_exists();
    }
    episode.Begin(consistent_path);
  }
  while (!episode.done()) {
    const Observation& obs = episode.Observe();
    const auto t = Clock::now();
    Action a;
    try {
      a = agent.Act(obs);
    } catch (const AgentFailure& e) {
      episode.FailAgent(e.what());
      break;
    }
    episode.AddAgentTime(since(t));
    episode.Apply(a);
  }
  return episode.Finish();
}

std::vector<EpisodeRecord> RunSuite(const AreaScene& where, const std::vector<NavTask>& tasks,
                                    const MakeAgentFn& make_agent, const SuiteOptions& options) {
  if (options.workers < 1) throw std::invalid_argument("workers must be at least 1");
  make_agent();  // an unknown agent or unreadable weights fail here, before any thread starts
  std::vector<EpisodeRecord> records(tasks.size());
  std::atomic<size_t> next{0};
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&]() {
    try {
      EpisodeExecutor executor;
      std::unique_ptr<Agent> agent = make_agent();
      for (size_t i = next++; i < tasks.size(); i = next++) {
        records[i] = executor.Run(where, tasks[i], *agent, EpisodeSeed(options.seed, tasks[i].id),
                                  options.episode);
        const int d = ++done;
        if (options.progress) {
          std::lock_guard<std::mutex> lock(progress_mutex);
          options.progress(d, static_cast<int>(tasks.size()), records[i]);
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next = tasks.size();
    }
  };
  const int k = std::min<int>(options.workers, std::max<size_t>(1, tasks.size()));
  std::vector<std::thread> threads;
  for (int i = 1; i < k; ++i) threads.emplace_back(work);
  work();
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  return records;
}

}  // namespace gnbench
