// docs/agents.md's in-process example: an agent of your own, registered beside the built-in ones
// and judged on the demo area's standard suite. scripts/test builds and runs it
// (tests/docs/CMakeLists.txt); run it yourself with build/example_cpp_agent.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "server/agents/builtin.h"
#include "server/area/bundle.h"
#include "server/eval/executor.h"
#include "server/eval/report.h"
#include "server/eval/task.h"

namespace {

// Drives forward and turns left when the centre of the depth image comes closer than 0.6 m.
class WallAvoider : public gnbench::Agent {
 public:
  std::string name() const override { return "wall_avoider"; }
  // Depth only, at 80 x 60 (the runner renders at the size an agent asks for).
  gnbench::AgentNeeds needs() const override {
    return {.depth = true, .depth_width = 80, .depth_height = 60};
  }
  void Reset(const gnbench::EpisodeContext&) override {}
  gnbench::Action Act(const gnbench::Observation& o) override {
    const gnbench::DepthImage& d = *o.depth;
    float nearest = 3.5f;  // the camera's clip distance
    for (int u = d.width / 3; u < 2 * d.width / 3; ++u)
      nearest = std::min(nearest, d.at(u, d.height / 2));
    gnbench::Action a;
    a.v = nearest > 0.6f ? 0.4 : 0.0;
    a.w = nearest > 0.6f ? 0.0 : 1.0;
    return a;
  }
};

}  // namespace

int main(int argc, char** argv) {
  const std::string demo_yaml = argc > 1 ? argv[1] : "maps/demo/demo.yaml";
  // The built-in agents, and ours beside them.
  gnbench::AgentRegistry registry = gnbench::BuiltinAgents(gnbench::DefaultModelsDir());
  registry.Add("wall_avoider", "drives until a wall is near, then turns left",
               [](const gnbench::AgentSpec&) { return std::make_unique<WallAvoider>(); });
  // The demo area's standard suite, judged by the one executor, two workers.
  const gnbench::Area area = gnbench::LoadArea(demo_yaml);
  const auto tasks = gnbench::AuthorsTasks(
      area, (std::filesystem::path(demo_yaml).parent_path() / "demo_tasks.json").string());
  gnbench::SuiteOptions options;
  options.workers = 2;
  for (const char* agent : {"wall_avoider", "expert"}) {
    const auto records = gnbench::RunSuite(
        {&area, gnbench::CompiledScene::Compile(area)}, tasks, [&] { return registry.Make(agent); },
        options);
    const gnbench::RunSummary s = gnbench::Summarize(area, tasks, records);
    std::printf("%s: %d of %d episodes succeeded\n", agent, s.success.successes, s.episodes);
  }
  return 0;
}
