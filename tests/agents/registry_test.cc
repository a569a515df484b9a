// The agent registry: the built-in agents by name, options checked, a models folder per spec, and
// clear errors naming the agent, the option or the file.
#include "server/agents/registry.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "server/agents/builtin.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(Registry, TheBuiltinAgentsByName) {
  const AgentRegistry r = BuiltinAgents(DefaultModelsDir());
  EXPECT_EQ(r.Names(), (std::vector<std::string>{"behavrnn", "expert", "graphnav", "graphnav_pf",
                                                 "gtl", "phasenet"}));
  for (const std::string& name : r.Names()) {
    EXPECT_EQ(r.Make(name)->name(), name);
    EXPECT_FALSE(r.Description(name).empty()) << name;
  }
  // What each is given: the expert is privileged, the learned agents see depth only.
  EXPECT_TRUE(r.Make("expert")->needs().pose);
  for (const char* learned : {"gtl", "graphnav", "graphnav_pf", "phasenet", "behavrnn"}) {
    EXPECT_TRUE(r.Make(learned)->needs().depth) << learned;
    EXPECT_FALSE(r.Make(learned)->needs().pose) << learned;
  }
  EXPECT_EQ(r.Resolve({"gtl"}).models_dir, DefaultModelsDir());
  EXPECT_EQ(r.Resolve({"gtl", "/elsewhere"}).models_dir, "/elsewhere");
}

TEST(Registry, BadNamesOptionsAndFoldersAreRefusedClearly) {
  const AgentRegistry r = BuiltinAgents(DefaultModelsDir());
  EXPECT_EQ(
      ErrorOf([&] { r.Make("nobody"); }),
      "unknown agent 'nobody' (known: behavrnn, expert, graphnav, graphnav_pf, gtl, phasenet)");
  EXPECT_EQ(ErrorOf([&] { r.Make({"graphnav_pf", "", {{"particles", "50"}}}); }).size(), 0u);
  EXPECT_EQ(ErrorOf([&] {
              r.Make({"graphnav_pf", "", {{"particles", "many"}}});
            }),
            "agent graphnav_pf: option particles must be an integer in 1..100000, got 'many'");
  EXPECT_EQ(ErrorOf([&] {
              r.Make({"gtl", "", {{"particles", "5"}}});
            }),
            "agent gtl: unknown option 'particles' (it takes none)");
  // A folder without weight files: the learned agents name the missing file; the expert needs none.
  testing::TempDir empty;
  const std::string missing = ErrorOf([&] { r.Make({"gtl", empty.path().string()}); });
  EXPECT_NE(missing.find((empty.path() / "cf.gnw").string()), std::string::npos) << missing;
  EXPECT_EQ(ErrorOf([&] { r.Make({"expert", empty.path().string()}); }), "");
  AgentRegistry mine;
  mine.Add("still", "stands still",
           [](const AgentSpec&) { return BuiltinAgents("").Make("expert"); });
  EXPECT_EQ(ErrorOf([&] { mine.Add("still", "again", nullptr); }),
            "agent registry: 'still' is already registered");
  EXPECT_TRUE(mine.Has("still"));
  EXPECT_FALSE(mine.Has("expert"));
}

}  // namespace
}  // namespace gnbench
