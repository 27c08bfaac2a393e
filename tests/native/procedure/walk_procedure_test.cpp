#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include "procedure_fixtures.h"
#include "walktune/error.h"
#include "walktune/procedure/walk_procedure.h"

namespace walktune {
namespace {

using testing::FixtureSkeleton;
using testing::LoadBvhSkeleton;
using testing::WorldPositions;

constexpr double kCycleSeconds = 1.1;

bool AllFinite(const Motion& m) {
  for (const auto& t : m.translations)
    if (!t.allFinite()) return false;
  for (const auto& q : m.rotations)
    if (!q.coeffs().allFinite()) return false;
  return true;
}

// Stance feet stay on their footprint and the IK reaches: while the foot pitches toes up or is flat
// the ankle is exactly on the footprint; once it rolls over its ball (toes down past the roll's onset)
// the toe joint is exactly where the flat foot put it, and within the roll's onset it is within 3 mm.
void ExpectPlantedFeet(const WalkRig& rig, const std::vector<double>& p, const Motion& m, int K,
                       const std::string& what) {
  const auto pos = WorldPositions(*rig.skeleton, m);
  const int n = rig.joint_count;
  const double L = p[kStepLength] * rig.leg_length_m;
  const double half_width = 0.5 * p[kStepWidth] * rig.leg_length_m;
  for (int s = 0; s < 2; ++s) {
    const int ankle = rig.roles.side[s].ankle, toe = rig.roles.side[s].toe;
    const Eigen::Vector3d toe_offset = rig.faced_rest_positions[size_t(toe)] - rig.faced_rest_positions[size_t(ankle)];
    for (int f = 0; f < m.frame_count; ++f) {
      const double phase = double(f) / K - (s == 0 ? 0.0 : 0.5);
      const double local = phase - std::floor(phase);
      if (local > 0.5) continue;  // Swing.
      const double cycle = std::floor(phase);
      const Eigen::Vector3d expected((s == 0 ? -1 : 1) * half_width, (s == 0 ? 0.0 : L) + 2.0 * L * cycle,
                                     rig.ankle_height_m[s]);
      const double pitch = ChannelCurve(p.data(), kChFootPitch, local);
      const Eigen::Vector3d got = pos[size_t(f) * n + size_t(ankle)];
      const Eigen::Vector3d got_toe = pos[size_t(f) * n + size_t(toe)];
      if (pitch >= 0.0) {
        ASSERT_LT((got - expected).norm(), 1e-6) << what << " side " << s << " frame " << f << " got "
                                                << got.transpose() << " expected " << expected.transpose();
      } else {
        const double tolerance = pitch <= -3.0 ? 1e-6 : 3e-3;
        ASSERT_LT((got_toe - (expected + toe_offset)).norm(), tolerance)
            << what << " side " << s << " frame " << f << " toe " << got_toe.transpose();
      }
    }
  }
}

TEST(WalkProcedure, RunsOnTheThreeFixtureSkeletons) {
  for (const std::string& name : testing::FixtureSkeletonNames()) {
    SCOPED_TRACE(name);
    const auto s = LoadBvhSkeleton(FixtureSkeleton(name));
    ASSERT_TRUE(s.roles.IsComplete()) << "roles of " << name << " (preset " << s.roles.preset << ")";
    const WalkRig rig = BuildWalkRig(s.clip.skeleton, s.roles);
    EXPECT_GT(rig.leg_length_m, 0.6);
    EXPECT_LT(rig.leg_length_m, 1.2);
    const std::vector<double> p = DefaultParams();
    const int K = 40;
    const Motion m = SynthesizeWalk(rig, p, 2, K, K / kCycleSeconds);
    EXPECT_EQ(m.frame_count, 2 * K);
    EXPECT_EQ(m.joint_count, s.clip.skeleton.joint_count());
    EXPECT_TRUE(AllFinite(m));
    ExpectPlantedFeet(rig, p, m, K, name);
    // The walk goes forward along +Y: the pelvis advances two steps a cycle.
    const auto pos = WorldPositions(s.clip.skeleton, m);
    const int n = rig.joint_count;
    const double advance = pos[size_t(K) * n + size_t(rig.roles.pelvis)].y() - pos[size_t(rig.roles.pelvis)].y();
    EXPECT_NEAR(advance, 2.0 * p[kStepLength] * rig.leg_length_m, 1e-9);
    // The head stays above the pelvis, the hands below the shoulders (arms hang, not a T-pose).
    for (int f = 0; f < m.frame_count; ++f) {
      const size_t row = size_t(f) * n;
      EXPECT_GT(pos[row + size_t(rig.roles.head)].z(), pos[row + size_t(rig.roles.pelvis)].z() + 0.3);
      for (int side = 0; side < 2; ++side)
        EXPECT_LT(pos[row + size_t(rig.roles.side[side].wrist)].z(),
                  pos[row + size_t(rig.roles.side[side].shoulder)].z() - 0.3)
            << "frame " << f;
    }
  }
}

// Rest orientation is respected: the same rest shape expressed with arbitrary non-identity
// rest_rotations (as a rig from Blender has) gives the same world motion.
TEST(WalkProcedure, RestRotationsDoNotChangeTheWorldMotion) {
  const auto s = LoadBvhSkeleton(FixtureSkeleton("mixamo_like.bvh"));
  const Skeleton& a = s.clip.skeleton;
  Skeleton b = a;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Eigen::Quaterniond> world(size_t(a.joint_count()));
  for (int j = 0; j < a.joint_count(); ++j) {
    Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
    q.normalize();
    b.rest_rotations[size_t(j)] = q;
    const int p = a.parents[size_t(j)];
    const Eigen::Quaterniond parent_world = p < 0 ? Eigen::Quaterniond::Identity() : world[size_t(p)];
    world[size_t(j)] = parent_world * q;
    // Same rest positions: a's world rotations are identity, so offsets are re-expressed.
    b.rest_translations[size_t(j)] = parent_world.conjugate() * a.rest_translations[size_t(j)];
    b.end_sites[size_t(j)] = world[size_t(j)].conjugate() * a.end_sites[size_t(j)];
  }
  const WalkRig ra = BuildWalkRig(a, s.roles), rb = BuildWalkRig(b, s.roles);
  const std::vector<double> p = DefaultParams();
  const int K = 32;
  const Motion ma = SynthesizeWalk(ra, p, 1, K, 30.0), mb = SynthesizeWalk(rb, p, 1, K, 30.0);
  const auto pa = WorldPositions(a, ma), pb = WorldPositions(b, mb);
  ASSERT_EQ(pa.size(), pb.size());
  double worst = 0.0;
  for (size_t i = 0; i < pa.size(); ++i) worst = std::max(worst, (pa[i] - pb[i]).norm());
  EXPECT_LT(worst, 1e-9);
  // And the poses are not trivially the rest pose.
  double moved = 0.0;
  for (const auto& q : mb.rotations) moved = std::max(moved, q.angularDistance(Eigen::Quaterniond::Identity()));
  EXPECT_GT(moved, 0.1);
}

// Right joints half a cycle later are the mirror image of the left joints, one step further on.
TEST(WalkProcedure, RightSideMirrorsLeftHalfACycleLater) {
  const auto s = LoadBvhSkeleton(FixtureSkeleton("cmu_like.bvh"));  // Left-right symmetric by design.
  const Skeleton& sk = s.clip.skeleton;
  const WalkRig rig = BuildWalkRig(sk, s.roles);
  std::vector<double> p = DefaultParams();
  // Unequal timings on purpose: the symmetry must not depend on them.
  std::mt19937_64 rng(3);
  for (int i = kKeyParamCount; i < kParamCount; ++i) p[size_t(i)] = std::uniform_real_distribution<double>(-1, 1)(rng);
  const int K = 48;
  const Motion m = SynthesizeWalk(rig, p, 2, K, 40.0);
  const auto pos = WorldPositions(sk, m);
  const int n = sk.joint_count();
  auto mirror_name = [](std::string name) {
    for (auto [a, b] : {std::pair<std::string, std::string>{"Left", "Right"}, {"Right", "Left"}}) {
      if (name.rfind(a, 0) == 0) return b + name.substr(a.size());
    }
    if (name.size() > 1 && (name[0] == 'L' || name[0] == 'R') && std::isupper(name[1]))
      return std::string(1, name[0] == 'L' ? 'R' : 'L') + name.substr(1);
    return name;
  };
  const double L = p[kStepLength] * rig.leg_length_m;
  int checked = 0;
  for (int j = 0; j < n; ++j) {
    const int mj = sk.Find(mirror_name(sk.names[size_t(j)]));
    ASSERT_GE(mj, 0) << sk.names[size_t(j)];
    for (int f = 0; f < K; ++f) {
      Eigen::Vector3d a = pos[size_t(f) * n + size_t(j)];
      a.x() = -a.x();
      a.y() += L;
      const Eigen::Vector3d b = pos[size_t(f + K / 2) * n + size_t(mj)];
      ASSERT_LT((a - b).norm(), 1e-9) << sk.names[size_t(j)] << " frame " << f;
      ++checked;
    }
  }
  EXPECT_EQ(checked, n * K);
}

// Velocity at the keys: with default timings the one-sided finite differences agree, and the jump
// between them shrinks in proportion to the sampling step (a true velocity jump would not shrink).
double WorstKeyJump(const WalkRig& rig, const std::vector<double>& p, int K) {
  const Motion m = SynthesizeWalk(rig, p, 2, K, 1.0);
  const auto pos = WorldPositions(*rig.skeleton, m);
  const int n = rig.joint_count;
  const double dt = 1.0 / K;  // Phase units: velocities per cycle.
  double worst = 0.0;
  for (int key = 1; key <= 4; ++key) {
    const int f = K / 2 + key * K / 4;  // Keys of the second cycle, away from the ends.
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector3d before = (pos[size_t(f) * n + j] - pos[size_t(f - 1) * n + j]) / dt;
      const Eigen::Vector3d after = (pos[size_t(f + 1) * n + j] - pos[size_t(f) * n + j]) / dt;
      worst = std::max(worst, (after - before).norm());
    }
  }
  return worst;
}

TEST(WalkProcedure, NoVelocityJumpAtKeysWithDefaultTimings) {
  const auto s = LoadBvhSkeleton(FixtureSkeleton("cmu_like.bvh"));
  const WalkRig rig = BuildWalkRig(s.clip.skeleton, s.roles);
  const std::vector<double> p = DefaultParams();
  const double coarse = WorstKeyJump(rig, p, 400), fine = WorstKeyJump(rig, p, 1600);
  // Smooth: the jump is acceleration * dt, so it shrinks 4x from K = 400 to 1600.
  EXPECT_LT(fine, 0.35 * coarse) << "coarse " << coarse << " fine " << fine;
  // The check has teeth: a strong ease-in at one key makes a real jump that does not shrink.
  std::vector<double> q = p;
  q[TimingParamIndex(kChShoulderSwing, 0, true)] = 1.0;
  q[TimingParamIndex(kChShoulderSwing, 1, false)] = -1.0;
  const double jc = WorstKeyJump(rig, q, 400), jf = WorstKeyJump(rig, q, 1600);
  EXPECT_GT(jf, 0.7 * jc) << "coarse " << jc << " fine " << jf;
  EXPECT_GT(jf, 10.0 * fine);
}

TEST(WalkProcedure, RunsOnTheSharedClipsSkeletons) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  int clips = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::SharedMocapDir())) {
    if (entry.path().extension() != ".bvh") continue;
    SCOPED_TRACE(entry.path().filename().string());
    const auto s = LoadBvhSkeleton(entry.path().string());
    ASSERT_TRUE(s.roles.IsComplete());
    const WalkRig rig = BuildWalkRig(s.clip.skeleton, s.roles);
    const std::vector<double> p = DefaultParams();
    const int K = 36;
    const Motion m = SynthesizeWalk(rig, p, 2, K, 30.0);
    EXPECT_TRUE(AllFinite(m));
    ExpectPlantedFeet(rig, p, m, K, entry.path().filename().string());
    ++clips;
  }
  EXPECT_GT(clips, 0);
}

TEST(WalkRig, RejectsAnIncompleteRoleMap) {
  const auto s = LoadBvhSkeleton(FixtureSkeleton("cmu_like.bvh"));
  RoleMap roles = s.roles;
  roles.side[1].knee = -1;
  try {
    BuildWalkRig(s.clip.skeleton, roles);
    FAIL() << "incomplete roles accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("incomplete"), std::string::npos) << e.what();
  }
}

TEST(WalkPoseJob, ValidateRejectsBadInput) {
  const auto s = LoadBvhSkeleton(FixtureSkeleton("cmu_like.bvh"));
  const WalkRig rig = BuildWalkRig(s.clip.skeleton, s.roles);
  std::vector<double> p = DefaultParams();
  const int K = 8, n = rig.joint_count;
  std::vector<Eigen::Vector3d> t(size_t(K) * n);
  std::vector<Eigen::Quaterniond> r(size_t(K) * n);
  WalkPoseJob job;
  job.rig = &rig;
  job.params = p.data();
  job.frames_per_cycle = K;
  job.output_frames = K;
  job.out_translations = t.data();
  job.out_rotations = r.data();
  EXPECT_TRUE(job.Validate());
  WalkPoseJob bad = job;
  bad.rig = nullptr;
  EXPECT_FALSE(bad.Validate());
  EXPECT_FALSE(bad.Run());
  bad = job;
  bad.out_rotations = nullptr;
  EXPECT_FALSE(bad.Validate());
  bad = job;
  bad.frames_per_cycle = 3;
  EXPECT_FALSE(bad.Validate());
  const int frames[] = {0, K};
  bad = job;
  bad.frames = frames;
  bad.frame_count = 2;
  EXPECT_FALSE(bad.Validate());
  p[kPelvisDrop] = -1.0;
  EXPECT_FALSE(job.Validate());
  EXPECT_THROW(SynthesizeWalk(rig, p, 1, K, 30.0), Error);
  p = DefaultParams();
  EXPECT_THROW(SynthesizeWalk(rig, p, 0, K, 30.0), Error);
  EXPECT_THROW(SynthesizeWalk(rig, p, 1, K, 0.0), Error);
}

// The joint-major output (what the objective's FK reads) holds exactly what the Eigen arrays get,
// for whole cycles and for a subset of frames and groups.
TEST(WalkPoseJob, JointMajorFieldsHoldTheSamePoses) {
  for (const std::string& name : testing::FixtureSkeletonNames()) {
    SCOPED_TRACE(name);
    const auto s = LoadBvhSkeleton(FixtureSkeleton(name));
    const WalkRig rig = BuildWalkRig(s.clip.skeleton, s.roles);
    const int K = 13, S = 16, n = rig.joint_count;
    std::vector<double> p = DefaultParams();
    p[kArmSwing] = Param(kArmSwing).upper;
    for (uint32_t groups : {uint32_t(kAllGroups), uint32_t(kGroupLeftArm | kGroupTrunk), uint32_t(kGroupRightLeg)}) {
      std::vector<Eigen::Vector3d> t(size_t(K) * n, Eigen::Vector3d::Constant(7.0));
      std::vector<Eigen::Quaterniond> r(size_t(K) * n, Eigen::Quaterniond(7.0, 7.0, 7.0, 7.0));
      std::vector<double> fields(size_t(n) * kPoseFieldCount * S, 7.0);
      const int frames[] = {0, 3, 4, 12};
      WalkPoseJob job;
      job.rig = &rig;
      job.params = p.data();
      job.frames_per_cycle = K;
      job.groups = groups;
      if (groups != kAllGroups) {
        job.frames = frames;
        job.frame_count = 4;
      }
      job.output_frames = K;
      job.out_translations = t.data();
      job.out_rotations = r.data();
      ASSERT_TRUE(job.Run());
      job.out_translations = nullptr;
      job.out_rotations = nullptr;
      job.out_fields = fields.data();
      job.field_stride = S;
      ASSERT_TRUE(job.Run());
      for (int k = 0; k < K; ++k)
        for (int j = 0; j < n; ++j) {
          const double* f = fields.data() + size_t(j) * kPoseFieldCount * S + k;
          const Eigen::Vector3d& tv = t[size_t(k) * n + j];
          const Eigen::Quaterniond& q = r[size_t(k) * n + j];
          const double expected[kPoseFieldCount] = {tv.x(), tv.y(), tv.z(), q.w(), q.x(), q.y(), q.z()};
          for (int field = 0; field < kPoseFieldCount; ++field)
            ASSERT_EQ(f[field * S], expected[field]) << "groups " << groups << " frame " << k << " joint " << j;
        }
    }
    // The field output needs a stride that holds every output frame, and one kind of output.
    std::vector<double> fields(size_t(n) * kPoseFieldCount * S);
    WalkPoseJob job;
    job.rig = &rig;
    job.params = p.data();
    job.frames_per_cycle = K;
    job.output_frames = K;
    job.out_fields = fields.data();
    job.field_stride = K;
    EXPECT_TRUE(job.Validate());
    job.field_stride = K - 1;
    EXPECT_FALSE(job.Validate());
    job.field_stride = S;
    job.out_fields = nullptr;
    EXPECT_FALSE(job.Validate());
  }
}

// The pose job visits only the joints the evaluated groups write and read.
TEST(WalkRig, VisitListsHoldTheGroupsAndWhatTheyRead) {
  const auto s = LoadBvhSkeleton(FixtureSkeleton("cmu_like.bvh"));
  const WalkRig rig = BuildWalkRig(s.clip.skeleton, s.roles);
  const int n = rig.joint_count;
  ASSERT_EQ(int(rig.visit_joints[kAllGroups].size()), n);
  EXPECT_TRUE(rig.visit_joints[0].empty());
  for (uint32_t mask = 1; mask < kAllGroups; ++mask) {
    const std::vector<int>& v = rig.visit_joints[mask];
    EXPECT_TRUE(std::is_sorted(v.begin(), v.end()));
    auto visited = [&](int j) { return std::find(v.begin(), v.end(), j) != v.end(); };
    for (int j = 0; j < n; ++j) {
      if (rig.group[j] & mask) EXPECT_TRUE(visited(j)) << "mask " << mask << " joint " << j;
      if (visited(j) && s.clip.skeleton.parents[j] >= 0) EXPECT_TRUE(visited(s.clip.skeleton.parents[j]));
    }
    if (mask & kGroupLeftArm) EXPECT_TRUE(visited(rig.arm_reference[0]));
    if (mask & kGroupTrunk) EXPECT_TRUE(visited(rig.roles.pelvis));
  }
  // The legs need nothing of the trunk or the arms.
  for (int j : rig.group_joints[4]) EXPECT_FALSE(std::count(rig.visit_joints[kGroupLeftLeg].begin(),
                                                           rig.visit_joints[kGroupLeftLeg].end(), j));
}

// The contract the annealer relies on: after a one-parameter change, re-evaluating only the frames
// of Influence().phase_intervals and the joints of Influence().groups reproduces a full evaluation;
// with a channel cache, resampling only the channels of Influence().channels does too.
TEST(WalkPoseJob, PartialReevaluationMatchesFullEvaluation) {
  for (const std::string& name : {std::string("rigify_metarig.bvh"), std::string("cmu_like.bvh")}) {
    const auto s = LoadBvhSkeleton(FixtureSkeleton(name));
    const WalkRig rig = BuildWalkRig(s.clip.skeleton, s.roles);
    const int K = 30, n = rig.joint_count;
    std::vector<double> p = DefaultParams();
    const Motion base = SynthesizeWalk(rig, p, 1, K, 30.0);
    std::vector<WalkChannelSamples> base_cache(static_cast<size_t>(K));
    {
      Motion m = base;
      WalkPoseJob job;
      job.rig = &rig;
      job.params = p.data();
      job.frames_per_cycle = K;
      job.output_frames = K;
      job.out_translations = m.translations.data();
      job.out_rotations = m.rotations.data();
      job.channel_cache = base_cache.data();
      ASSERT_TRUE(job.Run());
      for (size_t i = 0; i < m.translations.size(); ++i) {
        ASSERT_EQ(m.translations[i], base.translations[i]);
        ASSERT_EQ(m.rotations[i].coeffs(), base.rotations[i].coeffs());
      }
    }
    std::mt19937_64 rng(5);
    for (int trial = 0; trial < 80; ++trial) {
      const int index = trial < 26 ? trial : int(rng() % kParamCount);
      const ParamSpec& spec = Param(index);
      std::vector<double> q = p;
      q[size_t(index)] = spec.lower + 0.37 * (spec.upper - spec.lower);
      const Motion full = SynthesizeWalk(rig, q, 1, K, 30.0);
      const ParamInfluence inf = Influence(index);
      for (bool cached : {false, true}) {
        Motion partial = base;
        std::vector<WalkChannelSamples> cache = base_cache;
        std::vector<int> frames;
        for (int f = 0; f < K; ++f)
          if (inf.phase_intervals & (1u << FrameInterval(f, K))) frames.push_back(f);
        WalkPoseJob job;
        job.rig = &rig;
        job.params = q.data();
        job.frames_per_cycle = K;
        job.frames = frames.data();
        job.frame_count = int(frames.size());
        job.groups = inf.groups;
        job.output_frames = K;
        job.out_translations = partial.translations.data();
        job.out_rotations = partial.rotations.data();
        if (cached) {
          job.channel_cache = cache.data();
          job.resample_channels = inf.channels;
        }
        ASSERT_TRUE(job.Run());
        for (int f = 0; f < K; ++f)
          for (int j = 0; j < n; ++j) {
            const size_t i = size_t(f) * n + j;
            ASSERT_LT((partial.translations[i] - full.translations[i]).norm(), 1e-12)
                << name << " " << spec.name << (cached ? " cached" : "") << " frame " << f << " joint "
                << s.clip.skeleton.names[size_t(j)];
            ASSERT_LT(partial.rotations[i].angularDistance(full.rotations[i]), 1e-9)
                << name << " " << spec.name << (cached ? " cached" : "") << " frame " << f << " joint "
                << s.clip.skeleton.names[size_t(j)];
          }
      }
    }
  }
}

}  // namespace
}  // namespace walktune
