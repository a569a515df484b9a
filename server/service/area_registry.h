#pragma once
// The areas a server hosts: every area_X.yaml in its --maps folders plus the demo area, loaded at
// start and shared read-only; each area's scene is compiled once, on first use.
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "server/area/area.h"
#include "server/sim/scene.h"

namespace gnbench {

class AreaRegistry {
 public:
  // Loads every *.yaml bundle of the folders (later folders do not replace earlier names).
  // Throws BundleError for a malformed bundle, naming it.
  explicit AreaRegistry(const std::vector<std::string>& folders);

  std::vector<std::string> Names() const;
  // nullptr when unknown.
  const Area* Find(const std::string& name) const;
  // The area's compiled scene (compiled on first use, then shared).
  std::shared_ptr<const CompiledScene> Scene(const std::string& name) const;
  // The authors' task file beside the area's yaml (area_X_tasks.json), or "" when there is none.
  std::string AuthorsTasksFile(const std::string& name) const;

 private:
  std::map<std::string, std::unique_ptr<Area>> areas_;
  std::map<std::string, std::string> tasks_files_;
  mutable std::mutex mutex_;
  mutable std::map<std::string, std::shared_ptr<const CompiledScene>> scenes_;
};

}  // namespace gnbench
