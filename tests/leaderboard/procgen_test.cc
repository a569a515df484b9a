// The floors of procgen splits: a public split's are gnbench-make-floor's of its seeds, byte for
// byte; a hidden split's seeds come from the secret and its names give none; a written set is
// kept, and a damaged one written anew.
#include "server/leaderboard/procgen.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "server/area/bundle.h"
#include "server/floorgen/floor.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

namespace fs = std::filesystem;

Suite TwoSplits() {
  Suite suite;
  suite.name = "pg";
  SuiteSplit pub;
  pub.name = "val";
  pub.procgen = ProcgenSpec{3, 2, 41};
  SuiteSplit hid;
  hid.name = "test";
  hid.hidden = true;
  hid.procgen = ProcgenSpec{3, 4, 0};
  suite.splits = {pub, hid};
  return suite;
}

TEST(Procgen, PublicFloorsAreMakeFloorsOfTheirSeeds) {
  const Suite suite = TwoSplits();
  const SuiteSplit& val = suite.splits[0];
  EXPECT_EQ(ProcgenSeeds(suite, val, "any secret"), (std::vector<uint64_t>{41, 42, 43}));
  testing::TempDir tmp;
  const ProcgenFloors f = WriteProcgenFloors(suite, val, "s", (tmp.path() / "root").string());
  EXPECT_TRUE(f.written);
  EXPECT_EQ(f.folder, (tmp.path() / "root" / "pg" / "val").string());
  EXPECT_EQ(f.areas, (std::vector<std::string>{"floor_41", "floor_42", "floor_43"}));
  FloorOptions o;
  o.tasks = 2;
  MakeFloor(42, (tmp.path() / "own").string(), o);
  for (const char* suffix : {".yaml", ".png", ".mat", "_graph_auto.json", "_tasks.json"}) {
    const std::string file = std::string("floor_42") + suffix;
    EXPECT_EQ(testing::ReadFile(fs::path(f.folder) / file),
              testing::ReadFile(tmp.path() / "own" / file))
        << file;
  }
}

TEST(Procgen, HiddenSeedsComeFromTheSecretAndTheirNamesGiveNone) {
  const Suite suite = TwoSplits();
  const SuiteSplit& test = suite.splits[1];
  const std::vector<uint64_t> a = ProcgenSeeds(suite, test, "secret A");
  const std::vector<uint64_t> b = ProcgenSeeds(suite, test, "secret B");
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a, ProcgenSeeds(suite, test, "secret A"));
  EXPECT_EQ(std::set<uint64_t>(a.begin(), a.end()).size(), 3u);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NE(a[i], b[i]);
  Suite other = suite;
  other.splits[1].name = "test2";
  EXPECT_NE(ProcgenSeeds(other, other.splits[1], "secret A"), a) << "each split draws its own";

  testing::TempDir tmp;
  const std::string root = (tmp.path() / "root").string();
  const ProcgenFloors f = WriteProcgenFloors(suite, test, "secret A", root);
  EXPECT_EQ(f.areas, (std::vector<std::string>{"pg_test_001", "pg_test_002", "pg_test_003"}));
  for (size_t i = 0; i < f.areas.size(); ++i) {
    const fs::path yaml = fs::path(f.folder) / (f.areas[i] + ".yaml");
    const Area area = LoadArea(yaml.string());
    EXPECT_EQ(area.name, f.areas[i]);
    const std::string tasks = testing::ReadFile(fs::path(f.folder) / (f.areas[i] + "_tasks.json"));
    EXPECT_NE(tasks.find("\"area\": \"" + f.areas[i] + "\""), std::string::npos);
    size_t n = 0;
    for (size_t at = tasks.find("start_room"); at != std::string::npos;
         at = tasks.find("start_room", at + 1))
      ++n;
    EXPECT_EQ(n, 4u) << f.areas[i];
    // The floor is the seed's: the same cells as gnbench-make-floor's of that seed.
    FloorOptions o;
    o.tasks = 4;
    MakeFloor(a[i], (tmp.path() / "own").string(), o);
    const std::string own = "floor_" + std::to_string(a[i]);
    EXPECT_EQ(testing::ReadFile(fs::path(f.folder) / (f.areas[i] + ".png")),
              testing::ReadFile(tmp.path() / "own" / (own + ".png")));
    // Nothing of the folder names the seed.
    for (const auto& e : fs::directory_iterator(f.folder)) {
      EXPECT_EQ(testing::ReadFile(e.path()).find(std::to_string(a[i])), std::string::npos)
          << e.path();
    }
  }
}

TEST(Procgen, AWrittenSetIsKeptAndADamagedOneWrittenAnew) {
  const Suite suite = TwoSplits();
  const SuiteSplit& test = suite.splits[1];
  testing::TempDir tmp;
  const std::string root = (tmp.path() / "root").string();
  const ProcgenFloors first = WriteProcgenFloors(suite, test, "k", root);
  ASSERT_TRUE(first.written);
  const fs::path png = fs::path(first.folder) / "pg_test_002.png";
  const std::string bytes = testing::ReadFile(png);
  const ProcgenFloors again = WriteProcgenFloors(suite, test, "k", root);
  EXPECT_FALSE(again.written) << "the same seeds, names and tasks: kept";
  EXPECT_EQ(again.areas, first.areas);
  // Another secret: another set, in the same folder.
  const ProcgenFloors other = WriteProcgenFloors(suite, test, "other", root);
  EXPECT_TRUE(other.written);
  EXPECT_NE(testing::ReadFile(png), bytes);
  EXPECT_FALSE(fs::exists(first.folder + ".writing"));
  // A floor gone: the set is written anew, whole.
  WriteProcgenFloors(suite, test, "k", root);
  fs::remove(fs::path(first.folder) / "pg_test_003.yaml");
  EXPECT_TRUE(WriteProcgenFloors(suite, test, "k", root).written);
  EXPECT_EQ(testing::ReadFile(png), bytes);
  EXPECT_TRUE(fs::exists(fs::path(first.folder) / "pg_test_003.yaml"));
}

TEST(Procgen, ASetOfAnotherGeneratorIsWrittenAnew) {
  const Suite suite = TwoSplits();
  const SuiteSplit& val = suite.splits[0];
  testing::TempDir tmp;
  const std::string root = (tmp.path() / "root").string();
  const ProcgenFloors first = WriteProcgenFloors(suite, val, "k", root);
  ASSERT_TRUE(first.written);
  const fs::path manifest = fs::path(first.folder) / "procgen.json";
  nlohmann::json m = nlohmann::json::parse(testing::ReadFile(manifest));
  EXPECT_EQ(m.at("generator"), kFloorGenerator);
  // The same seeds, names and tasks, but floors of an older generator (or of none recorded).
  m["generator"] = kFloorGenerator - 1;
  std::ofstream(manifest) << m.dump();
  const fs::path png = fs::path(first.folder) / "floor_42.png";
  std::ofstream(png, std::ios::trunc) << "an older generator's floor";
  EXPECT_TRUE(WriteProcgenFloors(suite, val, "k", root).written);
  testing::TempDir made;
  MakeFloor(42, made.path().string(), FloorOptions{2, ""});
  EXPECT_EQ(testing::ReadFile(png), testing::ReadFile(made.path() / "floor_42.png"));
  m.erase("generator");
  std::ofstream(manifest) << m.dump();
  EXPECT_TRUE(WriteProcgenFloors(suite, val, "k", root).written);
  EXPECT_FALSE(WriteProcgenFloors(suite, val, "k", root).written);
}

}  // namespace
}  // namespace gnbench
