#include "server/jobs/area_registry.h"

#include <algorithm>
#include <filesystem>

#include "server/area/bundle.h"
#include "server/common/digest.h"

namespace gnbench {
namespace fs = std::filesystem;

AreaRegistry::AreaRegistry(const std::vector<std::string>& folders,
                           const std::vector<std::string>& hidden_folders,
                           const std::vector<std::string>& split_folders) {
  for (const int kind : {0, 1, 2}) {  // public, --hidden-maps, procgen splits'
    const bool hidden = kind > 0;
    const char* flag = kind == 0 ? "--maps" : kind == 1 ? "--hidden-maps" : "a procgen split";
    for (const std::string& folder : kind == 0   ? folders
                                     : kind == 1 ? hidden_folders
                                                 : split_folders) {
      if (!fs::is_directory(folder))
        throw std::invalid_argument(std::string(flag) + ": " + folder + " is not a folder");
      std::vector<fs::path> yamls;
      for (const auto& entry : fs::directory_iterator(folder)) {
        if (entry.path().extension() == ".yaml") yamls.push_back(entry.path());
      }
      std::sort(yamls.begin(), yamls.end());
      for (const fs::path& y : yamls) {
        const std::string name = y.stem().string();
        if (areas_.count(name)) {
          if (hidden && !hidden_.count(name)) {
            throw std::invalid_argument(std::string(flag) + ": " + y.string() + ": area '" + name +
                                        "' is also a public area (--maps)");
          }
          if (kind == 2) {
            throw std::invalid_argument(std::string(flag) + ": " + y.string() + ": area '" + name +
                                        "' is also a --hidden-maps area");
          }
          continue;
        }
        areas_[name] = std::make_unique<Area>(LoadArea(y.string()));
        yaml_files_[name] = y.string();
        if (hidden) hidden_.insert(name);
        if (kind == 1) operator_hidden_.insert(name);
        const fs::path tasks = y.parent_path() / (name + "_tasks.json");
        if (fs::exists(tasks)) tasks_files_[name] = tasks.string();
      }
    }
  }
}

std::vector<std::string> AreaRegistry::Names() const {
  std::vector<std::string> out;
  for (const auto& [name, area] : areas_) {
    if (!hidden_.count(name)) out.push_back(name);
  }
  return out;
}

std::vector<std::string> AreaRegistry::HiddenNames() const {
  return {operator_hidden_.begin(), operator_hidden_.end()};
}

std::vector<std::string> AreaRegistry::BundleFiles(const std::string& name) const {
  const Area* area = Find(name);
  if (!area) return {};
  std::vector<std::string> files = gnbench::BundleFiles(*area, yaml_files_.at(name));
  if (const std::string t = AuthorsTasksFile(name); !t.empty()) files.push_back(t);
  std::sort(files.begin(), files.end());
  return files;
}

std::string AreaRegistry::Digest(const std::string& name) const {
  const Area* area = Find(name);
  if (!area) return "";
  std::lock_guard<std::mutex> lock(mutex_);
  auto& d = digests_[name];
  if (d.empty()) d = FilesDigest(gnbench::BundleFiles(*area, yaml_files_.at(name)));
  return d;
}

const Area* AreaRegistry::Find(const std::string& name) const {
  auto it = areas_.find(name);
  return it == areas_.end() ? nullptr : it->second.get();
}

std::shared_ptr<const CompiledScene> AreaRegistry::Scene(const std::string& name) const {
  const Area* area = Find(name);
  if (!area) return nullptr;
  std::lock_guard<std::mutex> lock(mutex_);
  auto& scene = scenes_[name];
  if (!scene) scene = CompiledScene::Compile(*area);
  return scene;
}

std::string AreaRegistry::AuthorsTasksFile(const std::string& name) const {
  auto it = tasks_files_.find(name);
  return it == tasks_files_.end() ? "" : it->second;
}

}  // namespace gnbench
