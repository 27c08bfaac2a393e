#include <gtest/gtest.h>

#include <filesystem>

#include "reference_fk.h"
#include "synthetic_clips.h"
#include "test_paths.h"
#include "walktune/anim/local_to_model_job.h"
#include "walktune/bvh/bvh_reader.h"
#include "walktune/error.h"
#include "walktune/skeleton/clip_import.h"

namespace walktune {
namespace {

// Largest distance between the core's FK of an imported clip and the naive file-space chain.
double MaxErrorAgainstReference(const bvh::RawClip& raw, const ImportedClip& imported) {
  const std::vector<Eigen::Vector3d> core = ComputeModelPositions(imported.skeleton, imported.motion);
  const int n = imported.skeleton.joint_count();
  double worst = 0.0;
  for (int f = 0; f < raw.frame_count; ++f) {
    const std::vector<Eigen::Vector3d> ref =
        testing::ReferenceCorePositions(raw, f, imported.axis_conversion, imported.unit_scale);
    for (int j = 0; j < n; ++j) worst = std::max(worst, (core[size_t(f) * n + j] - ref[size_t(j)]).norm());
  }
  return worst;
}

// Largest distance between the FK positions of two imports of clips with the same hierarchy.
double MaxPositionDifference(const ImportedClip& a, const ImportedClip& b) {
  const std::vector<Eigen::Vector3d> pa = ComputeModelPositions(a.skeleton, a.motion);
  const std::vector<Eigen::Vector3d> pb = ComputeModelPositions(b.skeleton, b.motion);
  EXPECT_EQ(pa.size(), pb.size());
  double worst = 0.0;
  for (size_t i = 0; i < pa.size() && i < pb.size(); ++i) worst = std::max(worst, (pa[i] - pb[i]).norm());
  return worst;
}

TEST(ClipImportTest, BuildsSkeletonInMetresZUp) {
  const bvh::RawClip raw = testing::MixedLayoutClip(4, 1);
  const ImportedClip clip = ImportClip(raw);
  EXPECT_TRUE(clip.unit_detected);
  EXPECT_EQ(clip.unit_scale, kCentimetreMetres);
  EXPECT_EQ(clip.source, "mixed_layout");
  const Skeleton& s = clip.skeleton;
  ASSERT_EQ(s.joint_count(), 8);
  EXPECT_EQ(s.Find("LeftLeg"), 2);
  EXPECT_EQ(s.Find("Nope"), -1);
  EXPECT_EQ(s.parents[3], 2);
  // File (0, -44, 0) cm, Y up, forward -Z -> core (0, 0, -0.44) m.
  EXPECT_LT((s.rest_translations[2] - Eigen::Vector3d(0, 0, -0.44)).norm(), 1e-15);
  // End site (0, -5, 14) -> (0, -0.14, -0.05).
  EXPECT_TRUE(s.has_end_site[3]);
  EXPECT_LT((s.end_sites[3] - Eigen::Vector3d(0, -0.14, -0.05)).norm(), 1e-15);
  EXPECT_FALSE(s.has_end_site[1]);
  for (const Eigen::Quaterniond& q : s.rest_rotations) EXPECT_TRUE(q.isApprox(Eigen::Quaterniond::Identity()));
  EXPECT_EQ(s.rotation_orders[0], RotationOrder::kZYX);
  EXPECT_EQ(s.rotation_orders[2], RotationOrder::kXYZ);
  EXPECT_EQ(s.rotation_orders[3], RotationOrder::kYXZ);  // "Y X" completed with Z.
  EXPECT_EQ(s.rotation_orders[4], RotationOrder::kZXY);
  EXPECT_EQ(s.rotation_orders[5], RotationOrder::kZYX);  // No channels: the default.
  EXPECT_EQ(s.rotation_orders[6], RotationOrder::kXZY);
  EXPECT_EQ(clip.motion.frame_count, 4);
  EXPECT_EQ(clip.motion.joint_count, 8);
  EXPECT_NEAR(clip.motion.fps, 120.0, 1e-9);
}

TEST(ClipImportTest, TranslationsFollowPositionChannelsOrOffsets) {
  const bvh::RawClip raw = testing::MixedLayoutClip(3, 2);
  const ImportedClip clip = ImportClip(raw);
  const Eigen::Matrix3d c = clip.axis_conversion;
  for (int f = 0; f < 3; ++f) {
    const Eigen::Vector3d root_file(raw.Value(f, 0), raw.Value(f, 1), raw.Value(f, 2));
    EXPECT_LT((clip.motion.translation(f, 0) - c * (0.01 * root_file)).norm(), 1e-12);
    const int head_col = raw.joints[6].first_channel;
    const Eigen::Vector3d head_file(raw.Value(f, head_col + 3), raw.Value(f, head_col + 4),
                                    raw.Value(f, head_col + 5));
    EXPECT_LT((clip.motion.translation(f, 6) - c * (0.01 * head_file)).norm(), 1e-12);
    EXPECT_EQ(clip.motion.translation(f, 2), clip.skeleton.rest_translations[2]);
  }
}

TEST(ClipImportTest, RotationsAreConjugatedIntoCoreAxes) {
  const bvh::RawClip raw = testing::MixedLayoutClip(5, 3);
  const ImportedClip clip = ImportClip(raw);
  const Eigen::Matrix3d c = clip.axis_conversion;
  for (int f = 0; f < raw.frame_count; ++f) {
    const std::vector<Eigen::Matrix4d> world = testing::ReferenceFileMatrices(raw, f);
    for (size_t j = 0; j < raw.joints.size(); ++j) {
      // Local rotation in file axes from the reference chain, then R' = C R C^T.
      const int p = raw.joints[j].parent;
      const Eigen::Matrix3d local =
          p < 0 ? Eigen::Matrix3d(world[j].block<3, 3>(0, 0))
                : Eigen::Matrix3d(world[size_t(p)].block<3, 3>(0, 0).transpose() * world[j].block<3, 3>(0, 0));
      const Eigen::Matrix3d expected = c * local * c.transpose();
      EXPECT_LT((clip.motion.rotation(f, int(j)).toRotationMatrix() - expected).norm(), 1e-12);
    }
  }
}

TEST(ClipImportTest, ForwardKinematicsMatchesNaiveFileSpaceChain) {
  const bvh::RawClip raw = testing::MixedLayoutClip(20, 4);
  EXPECT_LT(MaxErrorAgainstReference(raw, ImportClip(raw)), 1e-12);
  ImportOptions other;
  other.axis_forward = "X";
  other.axis_up = "-Y";
  other.unit_scale = 0.02;
  const ImportedClip flipped = ImportClip(raw, other);
  EXPECT_FALSE(flipped.unit_detected);
  EXPECT_EQ(flipped.unit_scale, 0.02);
  EXPECT_LT(MaxErrorAgainstReference(raw, flipped), 1e-12);
}

TEST(ClipImportTest, ExportThenImportReproducesPositions) {
  const bvh::RawClip raw = testing::MixedLayoutClip(50, 5);
  const ImportedClip first = ImportClip(raw);
  const bvh::RawClip exported =
      ExportClip(first.skeleton, first.motion, raw, first.unit_scale, first.axis_conversion);
  ASSERT_EQ(exported.channel_count, raw.channel_count);
  ASSERT_EQ(exported.values.size(), raw.values.size());
  EXPECT_NEAR(exported.frame_time, raw.frame_time, 1e-15);
  for (size_t j = 0; j < raw.joints.size(); ++j) {
    EXPECT_EQ(exported.joints[j].channels, raw.joints[j].channels);
    EXPECT_LT((exported.joints[j].offset - raw.joints[j].offset).norm(), 1e-12);
    EXPECT_LT((exported.joints[j].end_site - raw.joints[j].end_site).norm(), 1e-12);
  }
  // Position channels come back in file units exactly where they were.
  for (int f = 0; f < raw.frame_count; ++f)
    for (int col : {0, 1, 2}) EXPECT_NEAR(exported.Value(f, col), raw.Value(f, col), 1e-10);
  EXPECT_LT(MaxPositionDifference(first, ImportClip(exported)), 1e-6);
}

TEST(ClipImportTest, ExportWritesContinuousCurves) {
  // A root yaw that turns through several whole turns: the file must not wrap it to +-180.
  bvh::RawClip raw;
  raw.source = "spin";
  testing::AddJoint(&raw, "Hips", -1, Eigen::Vector3d::Zero(),
                    {bvh::Channel::kXposition, bvh::Channel::kYposition, bvh::Channel::kZposition,
                     bvh::Channel::kZrotation, bvh::Channel::kYrotation, bvh::Channel::kXrotation});
  testing::AddJoint(&raw, "Head", 0, {0, 170, 0}, {bvh::Channel::kZrotation, bvh::Channel::kYrotation, bvh::Channel::kXrotation});
  raw.frame_count = 200;
  raw.frame_time = 1.0 / 30.0;
  for (int f = 0; f < raw.frame_count; ++f) {
    const double yaw = 7.0 * f;  // About the file's up axis Y: the middle channel of Z Y X.
    for (double v : {0.0, 0.0, 0.0, 5.0, yaw, 10.0, 0.0, 0.0, 0.0}) raw.values.push_back(v);
  }
  raw.channel_count = 9;
  const ImportedClip clip = ImportClip(raw, {0.01, "-Z", "Y"});
  const bvh::RawClip out = ExportClip(clip.skeleton, clip.motion, raw, 0.01, clip.axis_conversion);
  for (int f = 1; f < raw.frame_count; ++f)
    for (int col = 3; col < 6; ++col)
      EXPECT_LT(std::abs(out.Value(f, col) - out.Value(f - 1, col)), 20.0) << "frame " << f << " col " << col;
  EXPECT_LT(MaxPositionDifference(clip, ImportClip(out, {0.01, "-Z", "Y"})), 1e-9);
}

TEST(ClipImportTest, RejectsInvalidRawClips) {
  const bvh::RawClip good = testing::MixedLayoutClip(3, 6);
  auto expect_error = [](const bvh::RawClip& clip, const ImportOptions& options, const char* words) {
    try {
      ImportClip(clip, options);
      ADD_FAILURE() << "expected an error mentioning '" << words << "'";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      EXPECT_EQ(e.file(), clip.source);
    }
  };
  bvh::RawClip c = good;
  c.values.pop_back();
  expect_error(c, {}, "values");
  c = good;
  c.joints[3].parent = 5;
  expect_error(c, {}, "'LeftFoot' has parent 5");
  c = good;
  c.joints[0].parent = 0;
  expect_error(c, {}, "root");
  c = good;
  c.joints.clear();
  expect_error(c, {}, "no joints");
  c = good;
  c.channel_count += 1;
  expect_error(c, {}, "channel_count");
  c = good;
  c.joints[2].channels.push_back(bvh::Channel::kXrotation);
  expect_error(c, {}, "same channel twice");
  c = good;
  c.values[4] = std::nan("");
  expect_error(c, {}, "frame 0, column 4");
  c = good;
  c.frame_time = 0;
  expect_error(c, {}, "Frame Time");
  c = good;
  c.joints[1].offset.x() = std::numeric_limits<double>::infinity();
  expect_error(c, {}, "OFFSET");
  expect_error(good, {-1.0, "-Z", "Y"}, "unit_scale");
  expect_error(good, {0.0, "Y", "Y"}, "same axis");
  // A figure 17500 units tall is no human in any known unit.
  c = good;
  for (bvh::RawJoint& j : c.joints) {
    j.offset *= 100.0;
    j.end_site *= 100.0;
  }
  expect_error(c, {}, "cannot detect the unit scale");
}

TEST(ClipImportTest, ExportRejectsMismatchedInputs) {
  const bvh::RawClip raw = testing::MixedLayoutClip(3, 7);
  const ImportedClip clip = ImportClip(raw);
  bvh::RawClip layout = raw;
  layout.joints[2].name = "Other";
  EXPECT_THROW(ExportClip(clip.skeleton, clip.motion, layout, 0.01, clip.axis_conversion), Error);
  layout = raw;
  layout.joints.pop_back();
  EXPECT_THROW(ExportClip(clip.skeleton, clip.motion, layout, 0.01, clip.axis_conversion), Error);
  Motion short_motion = clip.motion;
  short_motion.rotations.pop_back();
  EXPECT_THROW(ExportClip(clip.skeleton, short_motion, raw, 0.01, clip.axis_conversion), Error);
  EXPECT_THROW(ExportClip(clip.skeleton, clip.motion, raw, 0.0, clip.axis_conversion), Error);
  EXPECT_THROW(ExportClip(clip.skeleton, clip.motion, raw, 0.01, 2.0 * clip.axis_conversion), Error);
}

TEST(ClipImportTest, SharedClipsRoundTripWithinAMicrometre) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  int clips = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::SharedMocapDir())) {
    if (entry.path().extension() != ".bvh") continue;
    const bvh::RawClip raw = bvh::ReadBvhFile(entry.path().string());
    const ImportedClip clip = ImportClip(raw);
    EXPECT_EQ(clip.unit_scale, kCmuUnitMetres) << entry.path().filename();
    const bvh::RawClip back = ExportClip(clip.skeleton, clip.motion, raw, clip.unit_scale, clip.axis_conversion);
    EXPECT_LT(MaxPositionDifference(clip, ImportClip(back)), 1e-6) << entry.path().filename();
    ++clips;
  }
  EXPECT_EQ(clips, 22);
}

}  // namespace
}  // namespace walktune
