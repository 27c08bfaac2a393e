#include <gtest/gtest.h>

#include <filesystem>

#include "synthetic_clips.h"
#include "test_paths.h"
#include "walktune/bvh/bvh_reader.h"
#include "walktune/skeleton/clip_import.h"

namespace walktune {
namespace {

// A stick figure of the given height in file units, standing along `up`.
bvh::RawClip StickFigure(double height_units, const Eigen::Vector3d& up, const std::string& root_name) {
  bvh::RawClip clip;
  testing::AddJoint(&clip, root_name, -1, Eigen::Vector3d::Zero(), {});
  testing::AddJoint(&clip, "Leg", 0, -0.5 * height_units * up, {});
  clip.joints.back().has_end_site = true;
  clip.joints.back().end_site = -0.05 * height_units * up;
  testing::AddJoint(&clip, "Neck", 0, 0.35 * height_units * up, {});
  clip.joints.back().has_end_site = true;
  clip.joints.back().end_site = 0.1 * height_units * up;
  return clip;
}

TEST(UnitDetectionTest, PicksTheUnitThatMakesAHuman) {
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  EXPECT_EQ(DetectUnitScale(StickFigure(1.75 / kCmuUnitMetres, y, "Hips")), kCmuUnitMetres);
  EXPECT_EQ(DetectUnitScale(StickFigure(175, y, "Hips")), kCentimetreMetres);
  EXPECT_EQ(DetectUnitScale(StickFigure(69, y, "Hips")), kInchMetres);
  EXPECT_EQ(DetectUnitScale(StickFigure(1750, y, "Hips")), 0.001);
  EXPECT_EQ(DetectUnitScale(StickFigure(1.75, y, "Hips")), 1.0);
}

TEST(UnitDetectionTest, MeasuresAlongTheGivenUpAxis) {
  const bvh::RawClip z_up = StickFigure(175, Eigen::Vector3d::UnitZ(), "Hips");
  EXPECT_EQ(DetectUnitScale(z_up, "Z"), kCentimetreMetres);
  EXPECT_EQ(DetectUnitScale(z_up, "-Z"), kCentimetreMetres);
  // Along Y the figure has no height at all.
  EXPECT_EQ(DetectUnitScale(z_up, "Y"), 0.0);
}

TEST(UnitDetectionTest, CmuNamesPreferCmuUnitsWhenTheStrictRangesMiss) {
  // 46 units is 2.60 m in CMU units and 1.17 m in inches: neither is in 1.2-2.2 m, and inches is the
  // nearer to a typical height. With cgspeed's joint names the file is read in CMU units.
  bvh::RawClip clip = StickFigure(46, Eigen::Vector3d::UnitY(), "Hips");
  EXPECT_EQ(DetectUnitScale(clip), kInchMetres);
  clip.joints[1].name = "LHipJoint";
  clip.joints[2].name = "LowerBack";
  EXPECT_EQ(DetectUnitScale(clip), kCmuUnitMetres);
}

TEST(UnitDetectionTest, NothingFitsGivesZero) {
  EXPECT_EQ(DetectUnitScale(StickFigure(9000, Eigen::Vector3d::UnitY(), "Hips")), 0.0);
  EXPECT_EQ(DetectUnitScale(bvh::RawClip()), 0.0);
  EXPECT_THROW(DetectUnitScale(StickFigure(175, Eigen::Vector3d::UnitY(), "Hips"), "Q"), Error);
}

TEST(UnitDetectionTest, AllSharedCmuClipsDetectCmuUnits) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  int clips = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::SharedMocapDir())) {
    if (entry.path().extension() != ".bvh") continue;
    const bvh::RawClip clip = bvh::ReadBvhFile(entry.path().string());
    EXPECT_EQ(DetectUnitScale(clip), kCmuUnitMetres) << entry.path().filename();
    ++clips;
  }
  EXPECT_EQ(clips, 22);
}

}  // namespace
}  // namespace walktune
