#include "server/eval/suite.h"

#include <atomic>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "server/eval/expert.h"

namespace gnbench {

namespace {
std::mutex& RegistryMutex() {
  static std::mutex m;
  return m;
}
std::map<std::string, AgentFactory>& Registry() {
  static std::map<std::string, AgentFactory> r = {{"expert", [] { return std::make_unique<ExpertAgent>(); }}};
  return r;
}
}  // namespace

void RegisterAgent(const std::string& name, AgentFactory factory) {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  Registry()[name] = std::move(factory);
}

std::vector<std::string> AgentNames() {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  std::vector<std::string> names;
  for (const auto& [n, f] : Registry()) names.push_back(n);
  return names;
}

std::unique_ptr<Agent> MakeAgent(const std::string& name) {
  AgentFactory factory;
  {
    std::lock_guard<std::mutex> lock(RegistryMutex());
    auto it = Registry().find(name);
    if (it != Registry().end()) factory = it->second;
  }
  if (factory) return factory();
  std::string known;
  for (const auto& n : AgentNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown agent '" + name + "' (known: " + known + ")");
}

std::vector<EpisodeRecord> RunSuite(const Area& area, std::shared_ptr<const CompiledScene> scene,
                                    const std::vector<NavTask>& tasks, const std::string& agent,
                                    const SuiteOptions& options) {
  MakeAgent(agent);  // validates the name before any thread starts
  if (options.workers < 1) throw std::invalid_argument("workers must be at least 1");
  std::vector<EpisodeRecord> records(tasks.size());
  std::atomic<size_t> next{0};
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&]() {
    try {
      EpisodeRunner runner(scene, area, options.runner);
      std::unique_ptr<Agent> a = MakeAgent(agent);
      for (size_t i = next++; i < tasks.size(); i = next++) {
        records[i] = runner.Run(tasks[i], *a, options.seed * 1000003u + static_cast<unsigned>(tasks[i].id));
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
