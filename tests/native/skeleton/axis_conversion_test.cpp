#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "test_paths.h"
#include "walktune/error.h"
#include "walktune/skeleton/clip_import.h"

namespace walktune {
namespace {

TEST(AxisConversionTest, BlenderBvhDefaultMapsYUpToZUp) {
  const Eigen::Matrix3d c = AxisConversion("-Z", "Y");
  const Eigen::Vector3d v = c * Eigen::Vector3d(1, 2, 3);
  EXPECT_EQ(v, Eigen::Vector3d(1, -3, 2));  // (x, y, z) -> (x, -z, y), exactly.
}

TEST(AxisConversionTest, IdentityForCoreAxes) {
  EXPECT_EQ(AxisConversion("Y", "Z"), Eigen::Matrix3d::Identity());
}

TEST(AxisConversionTest, MatchesEveryPairBlenderPrinted) {
  // The table is the output of Blender 3.4.1's bpy_extras.io_utils.axis_conversion for all 36 pairs.
  const std::string path = testing::TestDataDir() + "/skeletons/blender_axis_conversion.txt";
  std::ifstream in(path);
  ASSERT_TRUE(in) << "cannot open " << path;
  int valid = 0, invalid = 0;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string forward, up, first;
    fields >> forward >> up >> first;
    if (first == "invalid") {
      EXPECT_THROW(AxisConversion(forward, up), Error) << forward << " " << up;
      ++invalid;
      continue;
    }
    Eigen::Matrix3d expected;
    expected(0, 0) = std::stod(first);
    for (int k = 1; k < 9; ++k) fields >> expected(k / 3, k % 3);
    ASSERT_TRUE(fields) << "bad line: " << line;
    EXPECT_EQ(AxisConversion(forward, up), expected) << forward << " " << up;
    EXPECT_NEAR(expected.determinant(), 1.0, 1e-12);
    ++valid;
  }
  EXPECT_EQ(valid, 24);
  EXPECT_EQ(invalid, 12);
}

TEST(AxisConversionTest, RejectsBadNamesAndPairs) {
  EXPECT_THROW(AxisConversion("Y", "Y"), Error);
  EXPECT_THROW(AxisConversion("Y", "-Y"), Error);
  try {
    AxisConversion("W", "Z");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("axis_forward"), std::string::npos) << e.what();
  }
  try {
    AxisConversion("-Z", "up");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("axis_up"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace walktune
