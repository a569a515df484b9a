#include "server/workers/episode_runner.h"

#include <chrono>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "server/agents/builtin.h"
#include "server/area/bundle.h"
#include "server/common/digest.h"
#include "server/eval/task.h"
#include "server/jobs/job_spec.h"

namespace gnbench {

EpisodeRunner::EpisodeRunner(std::string token, std::vector<std::string> maps, std::string models,
                             std::string weights_dir)
    : token_(std::move(token)),
      maps_(std::move(maps)),
      models_(std::move(models)),
      weights_dir_(std::move(weights_dir)),
      agents_(BuiltinAgents(models_)) {}

void EpisodeRunner::Authorize(grpc::ClientContext* ctx, double timeout_s) const {
  ctx->AddMetadata("authorization", "Bearer " + token_);
  ctx->set_deadline(std::chrono::system_clock::now() +
                    std::chrono::milliseconds(static_cast<long>(timeout_s * 1000)));
}

EpisodeRecord EpisodeRunner::Run(const proto::EpisodeLease& lease) {
  if (models_digest_.empty()) models_digest_ = FolderDigest(models_);
  if (lease.models_digest() != models_digest_) {
    throw std::runtime_error("this worker's --models " + models_ +
                             " differs from the server's (models digest)");
  }
  LoadedArea& where = AreaFor(lease.area(), lease.area_digest());
  std::vector<NavTask> tasks = TasksFromJson(lease.task_json(), "the lease's task");
  if (tasks.size() != 1) throw std::runtime_error("the lease holds no single task");
  // A list's ids are positions; the lease's one task keeps its id in the job's list.
  const auto id = nlohmann::json::parse(lease.task_json())["tasks"][0]["id"];
  if (!id.is_number_integer()) throw std::runtime_error("the lease's task has no id");
  tasks[0].id = id.get<int>();
  const std::string key = lease.spec().agent() + "@" + lease.weights();
  auto& agent = agents_by_key_[key];
  if (!agent) {
    if (!lease.weights().empty() && weights_dir_.empty())
      throw std::runtime_error("the episode needs a submission's weights and no --weights-dir");
    agent = agents_.Make(AgentSpec{
        lease.spec().agent(), lease.weights().empty() ? "" : weights_dir_ + "/" + lease.weights()});
  }
  return executor_.Run({&where.area, where.scene}, tasks[0], *agent, lease.seed(),
                       EpisodeOptionsOf(lease.spec()));
}

EpisodeRunner::LoadedArea& EpisodeRunner::AreaFor(const std::string& name,
                                                  const std::string& digest) {
  auto it = areas_.find(name);
  if (it == areas_.end()) {
    const std::string yaml = FindAreaYaml(maps_, name, "--maps");
    auto loaded = std::make_unique<LoadedArea>();
    loaded->area = LoadArea(yaml);
    loaded->digest = FilesDigest(BundleFiles(loaded->area, yaml));
    loaded->scene = CompiledScene::Compile(loaded->area);
    it = areas_.emplace(name, std::move(loaded)).first;
  }
  if (it->second->digest != digest) {
    throw std::runtime_error("this worker's copy of area " + name +
                             " differs from the server's (area digest)");
  }
  return *it->second;
}

}  // namespace gnbench
