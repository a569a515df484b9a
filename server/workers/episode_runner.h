#pragma once
// What a worker runs: a leased episode, on the areas and networks of its own folders, each checked
// against the server's digest so that a worker with other files refuses rather than run different
// episodes.
#include <grpcpp/grpcpp.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "proto/gnbench.pb.h"
#include "server/agents/registry.h"
#include "server/area/area.h"
#include "server/eval/executor.h"
#include "server/sim/scene.h"

namespace gnbench {

class EpisodeRunner {
 public:
  EpisodeRunner(std::string token, std::vector<std::string> maps, std::string models,
                std::string weights_dir);
  // The worker token and a deadline of `timeout_s` on a call to the server.
  void Authorize(grpc::ClientContext* ctx, double timeout_s) const;
  // The episode's record, or throws std::runtime_error saying why this worker cannot run it.
  EpisodeRecord Run(const proto::EpisodeLease& lease);

 private:
  // An area this worker ran, loaded from its own folders, and its digest.
  struct LoadedArea {
    Area area;
    std::shared_ptr<const CompiledScene> scene;
    std::string digest;
  };
  LoadedArea& AreaFor(const std::string& name, const std::string& digest);

  std::string token_;
  std::vector<std::string> maps_;
  std::string models_, weights_dir_, models_digest_;
  AgentRegistry agents_;
  std::map<std::string, std::unique_ptr<LoadedArea>> areas_;
  std::map<std::string, std::unique_ptr<Agent>> agents_by_key_;
  EpisodeExecutor executor_;
};

}  // namespace gnbench
