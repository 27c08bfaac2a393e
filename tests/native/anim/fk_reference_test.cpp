// Forward kinematics on a real clip against an independent 4x4-matrix chain computed in the test.

#include <gtest/gtest.h>

#include "../skeleton/reference_fk.h"
#include "test_paths.h"
#include "walktune/anim/local_to_model_job.h"
#include "walktune/bvh/bvh_reader.h"
#include "walktune/skeleton/clip_import.h"

namespace walktune {
namespace {

TEST(FkReferenceTest, Cmu0701WalkMatchesMatrixChain) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  const bvh::RawClip raw = bvh::ReadBvhFile(testing::SharedClip("cmu_07_01_walk.bvh"));
  const ImportedClip clip = ImportClip(raw);
  ASSERT_EQ(clip.unit_scale, kCmuUnitMetres);
  const std::vector<Eigen::Vector3d> core = ComputeModelPositions(clip.skeleton, clip.motion);
  const int n = clip.skeleton.joint_count();
  // Blender's BVH convention by hand, not through AxisConversion: file (x, y, z) -> (x, -z, y).
  Eigen::Matrix3d y_up_to_z_up;
  y_up_to_z_up << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  int checked = 0;
  for (int frame : {1, 57, 150, 233, raw.frame_count - 1}) {
    const std::vector<Eigen::Vector3d> ref =
        testing::ReferenceCorePositions(raw, frame, y_up_to_z_up, 0.056444);
    for (const char* name : {"Hips", "LeftFoot", "RightToeBase", "Head", "LeftHand", "RightForeArm"}) {
      const int j = clip.skeleton.Find(name);
      ASSERT_GE(j, 0) << name;
      EXPECT_LT((core[size_t(frame) * n + j] - ref[size_t(j)]).norm(), 1e-9) << name << " frame " << frame;
      ++checked;
    }
    // And every other joint, for good measure.
    for (int j = 0; j < n; ++j) EXPECT_LT((core[size_t(frame) * n + j] - ref[size_t(j)]).norm(), 1e-9);
  }
  EXPECT_EQ(checked, 30);
  // A walking subject: the head is well above the feet on a motion frame.
  const int head = clip.skeleton.Find("Head"), foot = clip.skeleton.Find("LeftFoot");
  const double rise = core[size_t(100) * n + head].z() - core[size_t(100) * n + foot].z();
  EXPECT_GT(rise, 1.2);
  EXPECT_LT(rise, 1.9);
}

}  // namespace
}  // namespace walktune
