// A pose job with channel and target caches replans, in the frames it evaluates, only the parts of the
// plan whose channel samples changed (per side for the feet and the arms), and takes the sines and
// cosines of the rotations whose angles did not move from a memo. Both are caches of pure functions, so
// after any chain of changes the caches and the poses must be exactly, to the bit, what a job that
// plans every frame from scratch computes.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "procedure/walk_frame.h"
#include "procedure_fixtures.h"

namespace walktune {
namespace {

using procedure_internal::FrameTargets;
using testing::FixtureSkeleton;
using testing::LoadBvhSkeleton;

template <typename T>
bool SameBits(const T& a, const T& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * size_t(a.size())) == 0;
}
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }
bool SameBits(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) { return SameBits(a.coeffs(), b.coeffs()); }

// Field by field: the struct has padding, which memcmp would read.
bool SameBits(const FrameTargets& a, const FrameTargets& b) {
  bool same = SameBits(a.pelvis, b.pelvis) && SameBits(a.pelvis_delta, b.pelvis_delta) &&
              SameBits(a.spine_step, b.spine_step) && SameBits(a.spine_total, b.spine_total) &&
              SameBits(a.neck_step, b.neck_step);
  for (int s = 0; s < 2; ++s) {
    same = same && SameBits(a.ankle[s], b.ankle[s]) && SameBits(a.foot[s], b.foot[s]) &&
           SameBits(a.toe[s], b.toe[s]) && SameBits(a.pole[s], b.pole[s]) && SameBits(a.clavicle[s], b.clavicle[s]) &&
           SameBits(a.swing[s], b.swing[s]) && SameBits(a.abduction[s], b.abduction[s]) &&
           SameBits(a.elbow[s], b.elbow[s]) && SameBits(a.wrist[s], b.wrist[s]) &&
           SameBits(a.abducted_down[s], b.abducted_down[s]) &&
           SameBits(a.clavicle_rotation[s], b.clavicle_rotation[s]);
    for (int k = 0; k < 3; ++k) same = same && SameBits(a.arm_dir[s][k], b.arm_dir[s][k]);
  }
  return same;
}

struct CachedWalk {
  std::vector<double> fields;
  std::vector<WalkChannelSamples> channels;
  std::vector<FrameTargets> targets;
};

constexpr int kStride = 64;

// Runs a job over `frames` (all when empty) with the walk's caches; replan = plan every part.
void RunJob(const WalkRig& rig, const std::vector<double>& p, int K, const std::vector<int>& frames, uint32_t groups,
         uint32_t channels, bool replan, CachedWalk* w) {
  WalkPoseJob job;
  job.rig = &rig;
  job.params = p.data();
  job.frames_per_cycle = K;
  job.frames = frames.empty() ? nullptr : frames.data();
  job.frame_count = int(frames.size());
  job.groups = groups;
  job.output_frames = K;
  job.out_fields = w->fields.data();
  job.field_stride = kStride;
  job.channel_cache = w->channels.data();
  job.resample_channels = channels;
  job.target_cache = w->targets.data();
  job.replan = replan;
  ASSERT_TRUE(job.Run());
}

CachedWalk Fresh(const WalkRig& rig, const std::vector<double>& p, int K) {
  CachedWalk w;
  w.fields.assign(size_t(kStride) * rig.joint_count * kPoseFieldCount, 0.0);
  w.channels.resize(size_t(K));
  w.targets.resize(size_t(K));
  RunJob(rig, p, K, {}, kAllGroups, kAllChannels, true, &w);
  return w;
}

TEST(PlanCache, ReplanningWhatChangedGivesTheBitsOfAFullPlan) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const std::string& name : testing::FixtureSkeletonNames())
    for (int K : {30, 61}) {
      SCOPED_TRACE(name + ", " + std::to_string(K) + " frames");
      const auto s = LoadBvhSkeleton(FixtureSkeleton(name));
      const WalkRig rig = BuildWalkRig(s.clip.skeleton, s.roles);
      std::vector<double> p = DefaultParams();
      CachedWalk walk = Fresh(rig, p, K);
      for (int step = 0; step < 120; ++step) {
        // One to three parameters, mostly timings (a sided channel's moves one side per frame), now
        // and then a keyframe parameter; changes accumulate as an annealing chain's accepted moves do.
        const int count = 1 + int(rng() % 3);
        uint32_t groups = 0, intervals = 0, channels = 0;
        bool replan = false;
        for (int c = 0; c < count; ++c) {
          const int i = rng() % 4 == 0 ? int(rng() % kKeyParamCount) : kKeyParamCount + int(rng() % kTimingParamCount);
          p[size_t(i)] = Param(i).lower + u(rng) * (Param(i).upper - Param(i).lower);
          const ParamInfluence inf = Influence(i);
          groups |= inf.groups;
          intervals |= inf.phase_intervals;
          channels |= inf.channels;
          replan |= PlanReadsParam(i);
        }
        std::vector<int> frames;
        for (int f = 0; f < K; ++f)
          if (intervals & (1u << FrameInterval(f, K))) frames.push_back(f);
        if (groups == 0 || frames.empty()) continue;
        RunJob(rig, p, K, frames, groups, channels, replan, &walk);
        const CachedWalk full = Fresh(rig, p, K);
        for (int f = 0; f < K; ++f) {
          ASSERT_TRUE(SameBits(walk.targets[size_t(f)], full.targets[size_t(f)])) << "step " << step << " frame " << f;
          for (int ch = 0; ch < kChannelCount; ++ch) {
            const WalkChannelSamples &a = walk.channels[size_t(f)], &b = full.channels[size_t(f)];
            if (ChannelIsSided(ch))
              ASSERT_TRUE(SameBits(a.side[0][ch], b.side[0][ch]) && SameBits(a.side[1][ch], b.side[1][ch]))
                  << "step " << step << " frame " << f << " channel " << ch;
            else
              ASSERT_TRUE(SameBits(a.centre[ch], b.centre[ch]))
                  << "step " << step << " frame " << f << " channel " << ch;
          }
        }
        // The joints the job wrote, on its frames, are the full job's.
        for (int j = 0; j < rig.joint_count; ++j) {
          if (!(rig.group[size_t(j)] & groups)) continue;
          for (int field = 0; field < kPoseFieldCount; ++field)
            for (int f : frames) {
              const size_t at = (size_t(j) * kPoseFieldCount + field) * kStride + f;
              ASSERT_TRUE(SameBits(walk.fields[at], full.fields[at]))
                  << "step " << step << " joint " << s.clip.skeleton.names[size_t(j)] << " field " << field
                  << " frame " << f;
            }
        }
        // Now and then everything from scratch, as an objective's Reset does.
        if (step % 40 == 39) walk = Fresh(rig, p, K);
      }
    }
}

}  // namespace
}  // namespace walktune
