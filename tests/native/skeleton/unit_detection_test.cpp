#include <gtest/gtest.h>

#include <filesystem>

#include "humanoid_clip.h"
#include "test_paths.h"
#include "walktune/bvh/bvh_reader.h"
#include "walktune/error.h"
#include "walktune/skeleton/clip_import.h"

namespace walktune {
namespace {

using testing::Humanoid;
using testing::HumanoidLayout;

constexpr double kUnits[] = {kCmuUnitMetres, kCentimetreMetres, kInchMetres, 0.001, 1.0};

std::string Layout(double unit, bool z_up, bool folded) {
  return std::to_string(unit) + " m per unit, " + (z_up ? "Z" : "Y") + " up, " + (folded ? "folded" : "standing") +
         " rest";
}

TEST(UnitDetectionTest, EveryUnitAxisAndRestPoseFromTheLegs) {
  const testing::HumanoidPose walk = Humanoid(40, 25.0);
  for (double unit : kUnits)
    for (bool z_up : {false, true})
      for (bool folded : {false, true}) {
        const bvh::RawClip clip =
            HumanoidLayout(walk, unit, z_up ? testing::YToZ() : Eigen::Matrix3d::Identity(), folded);
        const UnitDetection u = DetectUnits(clip);
        EXPECT_EQ(u.metres_per_unit, unit) << Layout(unit, z_up, folded);
        EXPECT_EQ(u.rule, "leg") << Layout(unit, z_up, folded);
        EXPECT_NEAR(u.leg_length_units * unit, 0.84, 1e-9) << Layout(unit, z_up, folded);
        // Pelvis 0.95 m above the toe tips standing; the swing lowers it a little.
        EXPECT_GT(u.pelvis_height_units * unit, 0.85) << Layout(unit, z_up, folded);
        EXPECT_LT(u.pelvis_height_units * unit, 0.96) << Layout(unit, z_up, folded);
        EXPECT_TRUE(u.warnings.empty()) << Layout(unit, z_up, folded) << ": " << u.warnings.front();

        const UpAxisDetection up = DetectUpAxis(clip);
        EXPECT_EQ(up.axis, z_up ? "Z" : "Y") << Layout(unit, z_up, folded);
        EXPECT_EQ(up.rule, "motion");
        EXPECT_GT(up.agreement, 0.95);

        const ImportedClip imported = ImportClip(clip);
        EXPECT_EQ(imported.unit_scale, unit);
        EXPECT_TRUE(imported.unit_detected);
        EXPECT_EQ(imported.axis_up, z_up ? "Z" : "Y");
        EXPECT_EQ(imported.axis_forward, z_up ? "Y" : "-Z");
        EXPECT_TRUE(imported.warnings.empty());
      }
}

TEST(UnitDetectionTest, AnotherStudiosLayoutMeasuresLikeTheStandingOne) {
  // A static placeholder root above the hips, which carry the travel; 6 channels on every joint with
  // the positions restating the offsets; centimetres; folded rest.
  const testing::HumanoidPose walk = Humanoid(40, 25.0);
  const UnitDetection standing = DetectUnits(HumanoidLayout(walk, 0.01, Eigen::Matrix3d::Identity(), false));
  for (bool z_up : {false, true}) {
    const bvh::RawClip clip =
        HumanoidLayout(walk, 0.01, z_up ? testing::YToZ() : Eigen::Matrix3d::Identity(), true, /*studio=*/true);
    ASSERT_EQ(clip.joints[0].name, "joint_Root");
    const ImportedClip imported = ImportClip(clip);
    EXPECT_EQ(imported.unit_scale, kCentimetreMetres);
    EXPECT_EQ(imported.units.rule, "leg");
    EXPECT_NEAR(imported.units.leg_length_units, standing.leg_length_units, 1e-9);
    EXPECT_NEAR(imported.units.pelvis_height_units, standing.pelvis_height_units, 1e-9);
    EXPECT_EQ(imported.axis_up, z_up ? "Z" : "Y");
    EXPECT_TRUE(imported.warnings.empty()) << imported.warnings.front();
  }
}

TEST(UnitDetectionTest, WithoutRolesTheLongestBonePathDecides) {
  const testing::HumanoidPose walk = Humanoid(40, 25.0, 0.0, /*named=*/false);
  for (double unit : kUnits)
    for (bool folded : {false, true}) {
      const UnitDetection u = DetectUnits(HumanoidLayout(walk, unit, Eigen::Matrix3d::Identity(), folded), "Y");
      EXPECT_EQ(u.metres_per_unit, unit) << Layout(unit, false, folded);
      EXPECT_EQ(u.rule, "span");
      EXPECT_EQ(u.leg_length_units, 0.0);
      // Toe tip to the other side's fingertip: toe (end site and bone), shin, thigh, hip, spine, chest,
      // shoulder, arm, forearm, hand and its end site.
      const double toe_to_hip = 0.05 + std::hypot(0.06, 0.12) + 0.42 + 0.42 + std::hypot(0.1, 0.05);
      const double hips_to_fingertip = 0.1 + 0.2 + std::hypot(0.05, 0.15) + 0.12 + 0.28 + 0.25 + 0.08;
      EXPECT_NEAR(u.span_units * unit, toe_to_hip + hips_to_fingertip, 1e-9);
    }
  // And the up axis is not guessed silently: without roles it says so and keeps Y.
  const UpAxisDetection up = DetectUpAxis(HumanoidLayout(walk, 0.01, testing::YToZ(), true));
  EXPECT_EQ(up.rule, "default");
  EXPECT_EQ(up.axis, "Y");
  ASSERT_EQ(up.warnings.size(), 1u);
  EXPECT_NE(up.warnings[0].find("up axis not detected"), std::string::npos) << up.warnings[0];
}

TEST(UnitDetectionTest, DisagreeingEvidenceIsAWarningNamingBoth) {
  // A deep crouch over the whole clip: the legs say centimetres, the pelvis (0.53 m above the toes in
  // cm) fits inches better. The legs win, and the doubt is said.
  const bvh::RawClip clip = HumanoidLayout(Humanoid(20, 0.0, 90.0), 0.01, Eigen::Matrix3d::Identity(), true);
  const UnitDetection u = DetectUnits(clip);
  EXPECT_EQ(u.metres_per_unit, kCentimetreMetres);
  EXPECT_EQ(u.rule, "leg");
  ASSERT_EQ(u.warnings.size(), 1u);
  EXPECT_NE(u.warnings[0].find("unit evidence disagrees"), std::string::npos) << u.warnings[0];
  EXPECT_NE(u.warnings[0].find("inches"), std::string::npos) << u.warnings[0];
  EXPECT_NE(u.warnings[0].find("cm"), std::string::npos) << u.warnings[0];
  const ImportedClip imported = ImportClip(clip);
  EXPECT_EQ(imported.warnings, u.warnings);
}

TEST(UnitDetectionTest, AFigureOfNoHumanSizeIsAnError) {
  // Legs of 84 km in metres fit no unit; nor do the pelvis or the bone paths.
  const bvh::RawClip clip = HumanoidLayout(Humanoid(10, 10.0), 1e-5, Eigen::Matrix3d::Identity(), false);
  EXPECT_EQ(DetectUnits(clip).metres_per_unit, 0.0);
  try {
    ImportClip(clip);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot detect the unit scale"), std::string::npos) << e.what();
  }
  ImportOptions given;
  given.unit_scale = 1e-5;
  EXPECT_EQ(ImportClip(clip, given).unit_scale, 1e-5);
  EXPECT_EQ(ImportClip(clip, given).units.rule, "given");
}

TEST(UnitDetectionTest, AnAmbiguousUpAxisIsAWarningAndAGivenOneWins) {
  // Half the frames standing along Y, half lying along Z: the mean direction is between the two.
  testing::HumanoidPose h = Humanoid(40, 0.0);
  const Eigen::Quaterniond lie(Eigen::AngleAxisd(0.5 * 3.14159265358979323846, Eigen::Vector3d::UnitX()));
  for (size_t f = 20; f < h.rotations.size(); ++f) h.rotations[f][0] = lie;
  const bvh::RawClip clip = HumanoidLayout(h, 0.01, Eigen::Matrix3d::Identity(), false);
  const UpAxisDetection up = DetectUpAxis(clip);
  EXPECT_EQ(up.rule, "default");
  EXPECT_EQ(up.axis, "Y");
  ASSERT_EQ(up.warnings.size(), 1u);
  EXPECT_NE(up.warnings[0].find("up axis ambiguous"), std::string::npos) << up.warnings[0];
  ImportOptions given;
  given.axis_up = "Z";
  const ImportedClip imported = ImportClip(clip, given);
  EXPECT_EQ(imported.axis_up, "Z");
  EXPECT_EQ(imported.up.rule, "given");
  EXPECT_EQ(imported.axis_forward, "Y");
  given.axis_forward = "X";
  EXPECT_EQ(ImportClip(clip, given).axis_forward, "X");
}

TEST(UnitDetectionTest, DefaultForwardKeepsTheConversionARotationFromBlendersDefault) {
  EXPECT_EQ(DefaultForwardAxis("Y"), "-Z");
  EXPECT_EQ(DefaultForwardAxis("Z"), "Y");
  EXPECT_EQ(DefaultForwardAxis("-Y"), "Z");
  EXPECT_EQ(DefaultForwardAxis("-Z"), "-Y");
  EXPECT_EQ(DefaultForwardAxis("X"), "-Z");
  EXPECT_TRUE(AxisConversion(DefaultForwardAxis("Z"), "Z").isIdentity(1e-12));
  EXPECT_THROW(DefaultForwardAxis("Q"), Error);
}

TEST(UnitDetectionTest, AllSharedCmuClipsDetectCmuUnitsAndYUp) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  int clips = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::SharedMocapDir())) {
    if (entry.path().extension() != ".bvh") continue;
    const bvh::RawClip clip = bvh::ReadBvhFile(entry.path().string());
    const UnitDetection u = DetectUnits(clip);
    EXPECT_EQ(u.metres_per_unit, kCmuUnitMetres) << entry.path().filename();
    EXPECT_EQ(u.rule, "leg") << entry.path().filename();
    EXPECT_TRUE(u.warnings.empty()) << entry.path().filename() << ": " << u.warnings.front();
    EXPECT_EQ(DetectUpAxis(clip).axis, "Y") << entry.path().filename();
    ++clips;
  }
  EXPECT_EQ(clips, 22);
}

}  // namespace
}  // namespace walktune
