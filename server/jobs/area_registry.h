#pragma once
// The areas a server hosts: every area_X.yaml in its --maps folders plus the demo area, loaded at
// start and shared read-only; each area's scene is compiled once, on first use.
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "server/area/area.h"
#include "server/sim/scene.h"

namespace gnbench {

class AreaRegistry {
 public:
  // Loads every *.yaml bundle of the folders (later folders do not replace earlier names), and
  // the hidden ones of `hidden_folders` (--hidden-maps: a leaderboard's test areas, which no
  // participant gets; a hidden name may not also be public) and of `split_folders` (hidden as
  // well, the floors of hidden procgen splits: each split names its own, so they are not among
  // HiddenNames()). Throws BundleError for a malformed bundle, naming it, and
  // std::invalid_argument for a name both hidden and public or given twice.
  explicit AreaRegistry(const std::vector<std::string>& folders,
                        const std::vector<std::string>& hidden_folders = {},
                        const std::vector<std::string>& split_folders = {});

  // The public areas, by name (hidden ones are listed only as a suite's split).
  std::vector<std::string> Names() const;
  // The --hidden-maps areas: those of the hidden splits that run on every such area.
  std::vector<std::string> HiddenNames() const;
  bool IsHidden(const std::string& name) const { return hidden_.count(name) > 0; }
  size_t HiddenCount() const { return hidden_.size(); }  // of either kind
  // The area's bundle files (yaml, picture, .mat, graph, authors' tasks when present), sorted,
  // for a suite's digest.
  std::vector<std::string> BundleFiles(const std::string& name) const;
  // Sha256 of the bundle's files (gnbench::BundleFiles: no tasks file), computed once: what a
  // worker checks its own copy of the area against.
  std::string Digest(const std::string& name) const;
  // nullptr when unknown.
  const Area* Find(const std::string& name) const;
  // The area's compiled scene (compiled on first use, then shared).
  std::shared_ptr<const CompiledScene> Scene(const std::string& name) const;
  // The authors' task file beside the area's yaml (area_X_tasks.json), or "" when there is none.
  std::string AuthorsTasksFile(const std::string& name) const;

 private:
  std::map<std::string, std::unique_ptr<Area>> areas_;
  std::map<std::string, std::string> tasks_files_;
  std::map<std::string, std::string> yaml_files_;
  std::set<std::string> hidden_;
  std::set<std::string> operator_hidden_;  // of --hidden-maps
  mutable std::mutex mutex_;
  mutable std::map<std::string, std::shared_ptr<const CompiledScene>> scenes_;
  mutable std::map<std::string, std::string> digests_;
};

}  // namespace gnbench
