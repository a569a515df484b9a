#include "server/service/area_registry.h"

#include <algorithm>
#include <filesystem>

#include "server/area/bundle.h"

namespace gnbench {
namespace fs = std::filesystem;

AreaRegistry::AreaRegistry(const std::vector<std::string>& folders) {
  for (const std::string& folder : folders) {
    if (!fs::is_directory(folder))
      throw std::invalid_argument("--maps: " + folder + " is not a folder");
    std::vector<fs::path> yamls;
    for (const auto& entry : fs::directory_iterator(folder)) {
      if (entry.path().extension() == ".yaml") yamls.push_back(entry.path());
    }
    std::sort(yamls.begin(), yamls.end());
    for (const fs::path& y : yamls) {
      const std::string name = y.stem().string();
      if (areas_.count(name)) continue;
      areas_[name] = std::make_unique<Area>(LoadArea(y.string()));
      const fs::path tasks = y.parent_path() / (name + "_tasks.json");
      if (fs::exists(tasks)) tasks_files_[name] = tasks.string();
    }
  }
}

std::vector<std::string> AreaRegistry::Names() const {
  std::vector<std::string> out;
  for (const auto& [name, area] : areas_) out.push_back(name);
  return out;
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
