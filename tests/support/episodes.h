#pragma once
// What the episode tests share: a scripted agent, the demo-area fixture, and the executor bound to
// one area and options.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "server/area/bundle.h"
#include "server/eval/executor.h"
#include "server/eval/task.h"
#include "tests/support/test_support.h"

namespace gnbench::testing {

// The executor with one area and one set of options, as most tests run it.
class Runner {
 public:
  Runner(std::shared_ptr<const CompiledScene> scene, const Area& area,
         const EpisodeOptions& options = {})
      : where_{&area, std::move(scene)}, options_(options) {}
  EpisodeRecord Run(const NavTask& task, Agent& agent, unsigned seed) {
    return executor_.Run(where_, task, agent, seed, options_);
  }

 private:
  AreaScene where_;
  EpisodeOptions options_;
  EpisodeExecutor executor_;
};

// A factory for RunSuite that makes agents of type A.
template <typename A>
MakeAgentFn Make() {
  return [] { return std::make_unique<A>(); };
}

// A scripted agent for the semantics tests: a fixed command, and nothing privileged.
class ConstantAgent : public Agent {
 public:
  ConstantAgent(double v, double w) : v_(v), w_(w) {}
  std::string name() const override { return "constant"; }
  AgentNeeds needs() const override { return {}; }
  void Reset(const EpisodeContext&) override {}
  Action Act(const Observation& o) override {
    EXPECT_EQ(o.depth, nullptr);  // it asked for nothing and gets nothing
    EXPECT_FALSE(o.pose.has_value());
    EXPECT_EQ(o.node, -1);
    Action a;
    a.v = v_;
    a.w = w_;
    return a;
  }

 private:
  double v_, w_;
};

class DemoEval : public ::testing::Test {
 protected:
  void SetUp() override {
    area_ = LoadArea(DemoYaml());
    scene_ = CompiledScene::Compile(area_);
  }
  int N(const char* name) const { return area_.topo.FindNode(name); }
  std::string Name(int n) const { return n >= 0 ? area_.topo.nodes[n].name : std::string("none"); }
  NavTask Task(std::vector<std::string> plan, Pose2 start) const {
    NavTask t;
    t.area = area_.name;
    t.start = start;
    t.start_node = plan.front();
    t.goal_node = plan.back();
    t.plan = plan;
    return t;
  }
  Area area_;
  std::shared_ptr<const CompiledScene> scene_;
};

}  // namespace gnbench::testing
