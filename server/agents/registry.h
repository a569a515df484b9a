#pragma once
// The agents a program can run, by name. Each program builds one registry from what it links
// (BuiltinAgents in builtin.h: the expert and the GraphNav stack's agents) and makes agents from
// it by AgentSpec; nothing registers itself by side effect. The judge (server/eval) knows none of
// this: it is handed agents.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "server/eval/agent.h"

namespace gnbench {

// What to make: the agent's name, the models folder its networks are read from (empty: the
// registry's default; agents without networks ignore it), and options by name (each factory says
// which it takes; an option it does not take is refused).
struct AgentSpec {
  std::string name;
  std::string models_dir = "";
  std::map<std::string, std::string> options = {};
};

class AgentRegistry {
 public:
  using Factory = std::function<std::unique_ptr<Agent>(const AgentSpec&)>;
  explicit AgentRegistry(std::string default_models_dir = "")
      : default_models_dir_(std::move(default_models_dir)) {}
  // Throws std::invalid_argument when the name is taken.
  void Add(const std::string& name, const std::string& description, Factory factory);
  // Throws std::invalid_argument for an unknown name (listing the known ones) or option; the
  // factory's own errors (an unreadable weight file) pass through.
  std::unique_ptr<Agent> Make(const AgentSpec& spec) const;
  std::unique_ptr<Agent> Make(const std::string& name) const { return Make(AgentSpec{name}); }
  bool Has(const std::string& name) const { return entries_.count(name) > 0; }
  std::vector<std::string> Names() const;
  const std::string& Description(const std::string& name) const;
  const std::string& default_models_dir() const { return default_models_dir_; }
  // The spec with the default models folder filled in.
  AgentSpec Resolve(AgentSpec spec) const;

 private:
  struct Entry {
    std::string description;
    Factory factory;
  };
  std::string default_models_dir_;
  std::map<std::string, Entry> entries_;
};

// For factories: the spec's option `key` as an integer within [lo, hi], or `fallback` when absent;
// throws std::invalid_argument naming the agent and the option.
int IntOption(const AgentSpec& spec, const std::string& key, int fallback, int lo, int hi);
// Throws std::invalid_argument when the spec has an option outside `known`.
void CheckOptions(const AgentSpec& spec, const std::vector<std::string>& known);

}  // namespace gnbench
