// What server/common writes once: angles, reading a file, numbers as text, sha256 digests.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "server/common/angles.h"
#include "server/common/digest.h"
#include "server/common/file_io.h"
#include "server/common/format.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

TEST(Angles, RadiansKeepTheProjectsArithmetic) {
  // Every constant was written as degrees * pi / 180 before: the same doubles, bit for bit.
  EXPECT_EQ(Radians(36.0), 36.0 * 3.14159265358979323846 / 180.0);
  EXPECT_EQ(Radians(20.0), 20.0 * M_PI / 180.0);
  EXPECT_EQ(kPi, M_PI);
}

TEST(Angles, WrapAngleGivesTheHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(WrapAngle(3 * kPi), kPi);  // pi stays; -pi becomes pi
  EXPECT_DOUBLE_EQ(WrapAngle(-kPi), kPi);
  EXPECT_NEAR(WrapAngle(0.5 + 8 * kPi), 0.5, 1e-12);
  EXPECT_NEAR(WrapAngle(-0.5 - 6 * kPi), -0.5, 1e-12);
  EXPECT_EQ(WrapAngle(0.25), 0.25);
}

TEST(FileIo, ReadsBytesAndNamesWhatCouldNotBeRead) {
  testing::TempDir tmp;
  const std::string path = (tmp.path() / "a.bin").string();
  std::ofstream(path, std::ios::binary) << std::string("x\0y\n", 4);
  EXPECT_EQ(ReadFile(path), std::string("x\0y\n", 4));
  const std::string missing = (tmp.path() / "missing").string();
  try {
    ReadFile(missing, "--tls-key");
    FAIL() << "no error for a missing file";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "--tls-key: cannot read " + missing);
  }
  try {
    ReadFile(missing);
    FAIL() << "no error for a missing file";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "cannot read " + missing);
  }
}

TEST(Format, PrintsAnyLength) {
  EXPECT_EQ(Format("%.4f", 0.12345), "0.1235");
  EXPECT_EQ(Format("%.17g", 0.1), "0.10000000000000001");
  EXPECT_EQ(Format("%s-%d", std::string(300, 'a').c_str(), 7), std::string(300, 'a') + "-7");
  EXPECT_EQ(PercentOf(0.4567), "45.7");
  EXPECT_EQ(PercentOf(1.0), "100.0");
}

TEST(Digest, IsSha256OfLengthPrefixedParts) {
  // sha256("3:abc"), each part prefixed with its length and a colon.
  EXPECT_EQ(Sha256Hex({"abc"}), "aab5f9ae99b2e38fb462025c8f72f570c9c811705d2a4277dc855d7fa293fe97");
  EXPECT_NE(Sha256Hex({"ab", "c"}), Sha256Hex({"a", "bc"}));
  testing::TempDir tmp;
  const std::string a = (tmp.path() / "a").string(), b = (tmp.path() / "b").string();
  std::ofstream(a) << "abc";
  std::ofstream(b) << "de";
  EXPECT_EQ(FilesDigest({a, b}), Sha256Hex({"abc", "de"}));
  EXPECT_EQ(FolderDigest(tmp.path().string()), Sha256Hex({"a", "abc", "b", "de"}));
  EXPECT_THROW(FilesDigest({(tmp.path() / "none").string()}), std::invalid_argument);
}

}  // namespace
}  // namespace gnbench
