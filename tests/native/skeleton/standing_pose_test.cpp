#include <gtest/gtest.h>

#include <random>

#include "test_paths.h"
#include "walktune/anim/local_to_model_job.h"
#include "walktune/bvh/bvh_reader.h"
#include "walktune/error.h"
#include "walktune/procedure/params.h"
#include "walktune/procedure/walk_procedure.h"
#include "walktune/skeleton/clip_import.h"
#include "walktune/skeleton/roles.h"
#include "walktune/skeleton/standing_pose.h"

namespace walktune {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

// A walk the procedure makes on the project's T-pose fixture: a clip with planted feet, swinging
// arms and a travelling root, needing nothing from outside the repository.
ImportedClip FixtureWalk() {
  ImportedClip clip = ImportClip(bvh::ReadBvhFile(testing::TestDataDir() + "/bvh/skeletons/cmu_like.bvh"));
  const RoleMap roles = MapRoles(clip.skeleton.names, clip.skeleton.parents);
  const WalkRig rig = BuildWalkRig(clip.skeleton, roles);
  clip.motion = SynthesizeWalk(rig, DefaultParams(), 2, 36, 30.0);
  return clip;
}

// The same world motion with every joint frame turned: W''_j = W_j R_j. `rotation(j)` gives R_j.
// As a BVH file would store it (identity rest rotations, so the zero-rotation pose changes), or with
// R in the rest rotations (a rig whose bones have other axes on the same rest pose).
template <typename Rotation>
ImportedClip Reexpress(const ImportedClip& clip, Rotation rotation, bool into_rest = false) {
  const Skeleton& s = clip.skeleton;
  const int n = s.joint_count();
  std::vector<Quaterniond> R(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) R[size_t(j)] = rotation(j);
  ImportedClip out = clip;
  for (int j = 0; j < n; ++j) {
    const int p = s.parents[size_t(j)];
    const Quaterniond rp_inv = p >= 0 ? R[size_t(p)].conjugate() : Quaterniond::Identity();
    const Quaterniond rest = s.rest_rotations[size_t(j)];
    out.skeleton.rest_translations[size_t(j)] = rp_inv * s.rest_translations[size_t(j)];
    out.skeleton.rest_rotations[size_t(j)] = into_rest ? (rp_inv * rest * R[size_t(j)]).normalized()
                                                       : Quaterniond::Identity();
    out.skeleton.end_sites[size_t(j)] = R[size_t(j)].conjugate() * s.end_sites[size_t(j)];
    for (int t = 0; t < clip.motion.frame_count; ++t) {
      const size_t at = size_t(t) * n + j;
      const Quaterniond& pose = clip.motion.rotations[at];
      out.motion.translations[at] = rp_inv * clip.motion.translations[at];
      out.motion.rotations[at] = into_rest ? (R[size_t(j)].conjugate() * pose * R[size_t(j)]).normalized()
                                           : (rp_inv * rest * pose * R[size_t(j)]).normalized();
    }
  }
  return out;
}

Quaterniond RandomRotation(std::mt19937* rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  return Quaterniond(g(*rng), g(*rng), g(*rng), g(*rng)).normalized();
}

// Every joint frame turned so that the joint's first child lies along its local +X: the folded rest
// of the studio files (the zero-rotation pose is a figure folded onto its X axes).
ImportedClip Folded(const ImportedClip& clip) {
  const Skeleton& s = clip.skeleton;
  return Reexpress(clip, [&](int j) {
    for (int c = j + 1; c < s.joint_count(); ++c)
      if (s.parents[size_t(c)] == j && s.rest_translations[size_t(c)].norm() > 1e-6)
        return Quaterniond::FromTwoVectors(Vector3d::UnitX(), s.rest_translations[size_t(c)]);
    return Quaterniond::Identity();
  });
}

double MaxDistance(const std::vector<Vector3d>& a, const std::vector<Vector3d>& b) {
  EXPECT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) worst = std::max(worst, (a[i] - b[i]).norm());
  return worst;
}

double RotationDistance(const Quaterniond& a, const Quaterniond& b) { return a.angularDistance(b); }

TEST(StandingPoseTest, ReexpressedJointFramesGiveTheSameStandingSkeletonAndMotion) {
  const ImportedClip clip = FixtureWalk();
  std::mt19937 rng(7);
  const ImportedClip turned = Reexpress(clip, [&](int) { return RandomRotation(&rng); });
  ASSERT_LT(MaxDistance(ComputeModelPositions(clip.skeleton, clip.motion),
                        ComputeModelPositions(turned.skeleton, turned.motion)),
            1e-12);

  const RoleMap roles = MapRoles(clip.skeleton.names, clip.skeleton.parents);
  const std::vector<Quaterniond> S = ComputeStandingRotations(clip.skeleton, clip.motion, roles);
  const std::vector<Quaterniond> S2 = ComputeStandingRotations(turned.skeleton, turned.motion, roles);
  const Skeleton a = StandingSkeleton(clip.skeleton, S), b = StandingSkeleton(turned.skeleton, S2);
  const Motion ma = ToStandingMotion(clip.skeleton, clip.motion, S);
  const Motion mb = ToStandingMotion(turned.skeleton, turned.motion, S2);
  for (int j = 0; j < a.joint_count(); ++j) {
    SCOPED_TRACE(a.names[size_t(j)]);
    EXPECT_LT((a.rest_translations[size_t(j)] - b.rest_translations[size_t(j)]).norm(), 1e-12);
    EXPECT_LT((a.end_sites[size_t(j)] - b.end_sites[size_t(j)]).norm(), 1e-12);
    EXPECT_TRUE(b.rest_rotations[size_t(j)].isApprox(Quaterniond::Identity()));
  }
  double rotation_error = 0.0, translation_error = 0.0;
  for (size_t i = 0; i < ma.rotations.size(); ++i) {
    rotation_error = std::max(rotation_error, RotationDistance(ma.rotations[i], mb.rotations[i]));
    translation_error = std::max(translation_error, (ma.translations[i] - mb.translations[i]).norm());
  }
  EXPECT_LT(rotation_error, 1e-9);
  EXPECT_LT(translation_error, 1e-12);
}

TEST(StandingPoseTest, RigOffsetsDoNotDependOnTheBoneAxesOfTheSameRest) {
  const ImportedClip clip = FixtureWalk();
  std::mt19937 rng(11);
  const ImportedClip rig = Reexpress(clip, [&](int) { return RandomRotation(&rng); }, true);
  ASSERT_LT(MaxDistance(ComputeModelPositions(clip.skeleton, clip.motion),
                        ComputeModelPositions(rig.skeleton, rig.motion)),
            1e-12);
  const RoleMap roles = MapRoles(clip.skeleton.names, clip.skeleton.parents);
  const std::vector<Quaterniond> S = ComputeStandingRotations(clip.skeleton, clip.motion, roles);
  const std::vector<Quaterniond> S2 = ComputeStandingRotations(rig.skeleton, rig.motion, roles);
  const std::vector<Quaterniond> da = StandingOffsets(clip.skeleton, S), db = StandingOffsets(rig.skeleton, S2);
  for (size_t j = 0; j < da.size(); ++j) EXPECT_LT(RotationDistance(da[j], db[j]), 1e-9) << clip.skeleton.names[j];
  // The offsets of one carried to the other's bone frames give the other's standing rotations.
  const std::vector<Quaterniond> carried = StandingFromOffsets(rig.skeleton, da);
  for (size_t j = 0; j < S2.size(); ++j) EXPECT_LT(RotationDistance(carried[j], S2[j]), 1e-9);
}

TEST(StandingPoseTest, StandingMotionKeepsWorldPositionsAndGoesBackExactly) {
  const ImportedClip clip = Folded(FixtureWalk());
  const RoleMap roles = MapRoles(clip.skeleton.names, clip.skeleton.parents);
  const std::vector<Quaterniond> S = ComputeStandingRotations(clip.skeleton, clip.motion, roles);
  const Skeleton standing = StandingSkeleton(clip.skeleton, S);
  const Motion there = ToStandingMotion(clip.skeleton, clip.motion, S);
  EXPECT_LT(MaxDistance(ComputeModelPositions(clip.skeleton, clip.motion), ComputeModelPositions(standing, there)),
            1e-12);
  const Motion back = FromStandingMotion(clip.skeleton, there, S);
  double rotation_error = 0.0;
  for (size_t i = 0; i < back.rotations.size(); ++i)
    rotation_error = std::max(rotation_error, RotationDistance(back.rotations[i], clip.motion.rotations[i]));
  EXPECT_LT(rotation_error, 1e-9);
  EXPECT_LT(MaxDistance(back.translations, clip.motion.translations), 1e-12);
}

TEST(StandingPoseTest, AFoldedRestStandsUpWithStraightLegsAndHangingArms) {
  const ImportedClip clip = Folded(FixtureWalk());
  const RoleMap roles = MapRoles(clip.skeleton.names, clip.skeleton.parents);
  // The rest pose as stored is folded: the procedure refuses it.
  EXPECT_THROW(BuildWalkRig(clip.skeleton, roles), Error);
  const Skeleton standing = StandingSkeleton(clip.skeleton, ComputeStandingRotations(clip.skeleton, clip.motion, roles));
  const WalkRig rig = BuildWalkRig(standing, roles);
  const auto& P = rig.rest_world_positions;
  for (const LimbRoles& l : roles.side) {
    EXPECT_NEAR((P[size_t(l.knee)] - P[size_t(l.hip)]).normalized().z(), -1.0, 1e-9);
    EXPECT_NEAR((P[size_t(l.ankle)] - P[size_t(l.knee)]).normalized().z(), -1.0, 1e-9);
    EXPECT_NEAR((P[size_t(l.elbow)] - P[size_t(l.shoulder)]).normalized().z(), -1.0, 1e-9);
    EXPECT_NEAR((P[size_t(l.wrist)] - P[size_t(l.elbow)]).normalized().z(), -1.0, 1e-9);
    // The foot is as it stood at mid-stance: toes ahead (+Y) of the ankle.
    EXPECT_GT(P[size_t(l.toe)].y() - P[size_t(l.ankle)].y(), 0.0);
  }
  // Facing +Y: the left hip is at -X.
  EXPECT_LT(P[size_t(roles.limb(Side::kLeft).hip)].x(), P[size_t(roles.limb(Side::kRight).hip)].x());
  EXPECT_NEAR(rig.leg_length_m, BuildWalkRig(FixtureWalk().skeleton, roles).leg_length_m, 1e-12);
  EXPECT_GT(rig.rest_pelvis_height_m, 0.9 * rig.leg_length_m);
}

TEST(StandingPoseTest, ARigWithoutFramesUsesItsRestPose) {
  ImportedClip clip = ImportClip(bvh::ReadBvhFile(testing::TestDataDir() + "/bvh/skeletons/cmu_like.bvh"));
  clip.motion.frame_count = 0;
  clip.motion.translations.clear();
  clip.motion.rotations.clear();
  const RoleMap roles = MapRoles(clip.skeleton.names, clip.skeleton.parents);
  const std::vector<Quaterniond> S = ComputeStandingRotations(clip.skeleton, clip.motion, roles);
  const WalkRig rig = BuildWalkRig(StandingSkeleton(clip.skeleton, S), roles);
  // The T-pose arms come down; the standing legs of the fixture stay where they were (already straight).
  const LimbRoles& l = roles.limb(Side::kLeft);
  EXPECT_NEAR((rig.rest_world_positions[size_t(l.wrist)] - rig.rest_world_positions[size_t(l.shoulder)]).normalized().z(),
              -1.0, 1e-9);
  // Offsets give S back on the rig's frames.
  const std::vector<Quaterniond> again = StandingFromOffsets(clip.skeleton, StandingOffsets(clip.skeleton, S));
  for (size_t j = 0; j < S.size(); ++j) EXPECT_LT(RotationDistance(S[j], again[j]), 1e-12);
}

TEST(StandingPoseTest, StoredStandingRotationsAreCheckedAgainstTheSkeleton) {
  ImportedClip clip = FixtureWalk();
  const RoleMap roles = MapRoles(clip.skeleton.names, clip.skeleton.parents);
  clip.standing.assign(3, Quaterniond::Identity());
  EXPECT_THROW(StandingRotationsOf(clip, roles), Error);
  clip.standing.assign(size_t(clip.skeleton.joint_count()), Quaterniond(2.0, 0.0, 0.0, 0.0));
  EXPECT_THROW(StandingRotationsOf(clip, roles), Error);
  clip.standing.assign(size_t(clip.skeleton.joint_count()), Quaterniond::Identity());
  EXPECT_EQ(StandingRotationsOf(clip, roles).size(), size_t(clip.skeleton.joint_count()));
  EXPECT_THROW(StandingSkeleton(clip.skeleton, std::vector<Quaterniond>(2)), Error);
}

}  // namespace
}  // namespace walktune
