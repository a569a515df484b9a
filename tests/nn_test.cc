// server/nn against PyTorch: each behaviour network of both profiles (random weights with
// randomised BatchNorm statistics, exported by scripts/nn/export_fixture.py) and the committed
// trained compact weights reproduce PyTorch's output on a fixed input within 1e-4 relative
// error; bad weight files are refused naming the tensor.
#include <gtest/gtest.h>

#include <fstream>

#include "server/nn/behavior_net.h"
#include "server/nn/parity.h"
#include "tests/test_support.h"

namespace gnbench {
namespace {

namespace fs = std::filesystem;

double Parity(const fs::path& weights, const fs::path& fixture) {
  return FixtureParity(weights.string(), fixture.string());
}

const char* kNets[] = {"cf", "fd", "tl", "tr", "s"};

TEST(BehaviorNet, RandomWeightsOfBothProfilesMatchPyTorch) {
  for (const char* profile : {"compact", "paper"}) {
    const fs::path dir = testing::BinaryDir() / "nn_fixtures" / profile;
    for (const char* n : kNets) {
      const double rel = Parity(dir / (std::string(n) + ".gnw"), dir / (std::string(n) + ".fixture.gnw"));
      std::printf("%s %s: relative error %.2e\n", profile, n, rel);
      EXPECT_LE(rel, 1e-4) << profile << " " << n;
    }
  }
}

TEST(BehaviorNet, CommittedCompactWeightsMatchPyTorch) {
  const fs::path dir = testing::SourceDir() / "models" / "compact";
  int found = 0;
  for (const char* n : kNets) {
    const fs::path w = dir / (std::string(n) + ".gnw");
    if (!fs::exists(w)) continue;
    ++found;
    const double rel = Parity(w, dir / (std::string(n) + ".fixture.gnw"));
    std::printf("trained compact %s: relative error %.2e\n", n, rel);
    EXPECT_LE(rel, 1e-4) << n;
  }
  EXPECT_EQ(found, 5) << "models/compact should hold the five trained behaviour networks";
}

TEST(WeightFile, TruncatedOrCorruptedFilesNameTheTensor) {
  const fs::path src = testing::BinaryDir() / "nn_fixtures" / "compact" / "cf.gnw";
  const std::string bytes = testing::ReadFile(src);
  ASSERT_GT(bytes.size(), 1000u);
  testing::TempDir tmp;
  const fs::path cut = tmp.path() / "cut.gnw";
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() - 100);  // into the last conv's weights
  try {
    WeightFile::Load(cut.string());
    FAIL() << "a truncated file loaded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(cut.string() + ": tensor 'cnn.head.weight': truncated"), std::string::npos)
        << e.what();
  }
  std::string flipped = bytes;
  flipped[bytes.size() - 8 - 100] ^= 0x40;  // inside the last conv's weights (the bias is the last 8 bytes)
  const fs::path bad = tmp.path() / "bad.gnw";
  std::ofstream(bad, std::ios::binary) << flipped;
  try {
    WeightFile::Load(bad.string());
    FAIL() << "a corrupted file loaded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("tensor 'cnn.head.weight': checksum mismatch"), std::string::npos) << e.what();
  }
  const fs::path junk = tmp.path() / "junk.gnw";
  std::ofstream(junk, std::ios::binary) << "PK\x03\x04 not weights";
  EXPECT_THROW(WeightFile::Load(junk.string()), std::runtime_error);
  // The right file for the wrong network: shapes are checked by name.
  const WeightFile w = WeightFile::Load(src.string());
  try {
    w.Get("cnn.blocks.0.conv.weight", {16, 20, 5, 5});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("tensor 'cnn.blocks.0.conv.weight': shape [16,8,5,5], expected [16,20,5,5]"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace gnbench
