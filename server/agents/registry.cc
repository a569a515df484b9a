#include "server/agents/registry.h"

#include <algorithm>
#include <stdexcept>

namespace gnbench {

void AgentRegistry::Add(const std::string& name, const std::string& description, Factory factory) {
  if (name.empty()) throw std::invalid_argument("agent registry: an agent needs a name");
  if (entries_.count(name)) {
    throw std::invalid_argument("agent registry: '" + name + "' is already registered");
  }
  entries_[name] = {description, std::move(factory)};
}

std::vector<std::string> AgentRegistry::Names() const {
  std::vector<std::string> names;
  for (const auto& [n, e] : entries_) names.push_back(n);
  return names;
}

const std::string& AgentRegistry::Description(const std::string& name) const {
  auto it = entries_.find(name);
  if (it == entries_.end()) throw std::invalid_argument("unknown agent '" + name + "'");
  return it->second.description;
}

AgentSpec AgentRegistry::Resolve(AgentSpec spec) const {
  if (spec.models_dir.empty()) spec.models_dir = default_models_dir_;
  return spec;
}

std::unique_ptr<Agent> AgentRegistry::Make(const AgentSpec& spec) const {
  auto it = entries_.find(spec.name);
  if (it == entries_.end()) {
    std::string known;
    for (const auto& n : Names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown agent '" + spec.name + "' (known: " + known + ")");
  }
  return it->second.factory(Resolve(spec));
}

void CheckOptions(const AgentSpec& spec, const std::vector<std::string>& known) {
  for (const auto& [key, value] : spec.options) {
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw std::invalid_argument("agent " + spec.name + ": unknown option '" + key + "'" +
                                  (list.empty() ? " (it takes none)" : " (it takes " + list + ")"));
    }
  }
}

int IntOption(const AgentSpec& spec, const std::string& key, int fallback, int lo, int hi) {
  auto it = spec.options.find(key);
  if (it == spec.options.end()) return fallback;
  size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(it->second, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != it->second.size() || v < lo || v > hi) {
    throw std::invalid_argument("agent " + spec.name + ": option " + key +
                                " must be an integer in " + std::to_string(lo) + ".." +
                                std::to_string(hi) + ", got '" + it->second.substr(0, 40) + "'");
  }
  return v;
}

}  // namespace gnbench
