#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "procedure_fixtures.h"
#include "walktune/gait/gait_analysis.h"
#include "walktune/procedure/walk_procedure.h"

// Step length and step height are geometric truths of the generated walk: the gait analysis that
// measures MoCap measures them back from the generated joint positions.
namespace walktune {
namespace {

using testing::FixtureSkeleton;
using testing::LoadBvhSkeleton;
using testing::WalkParams;
using testing::WorldPositions;

constexpr double kToleranceM = 0.01;      // Issue: within 1 cm.
constexpr double kMaxSlideM = 0.002;      // Issue: stance slide <= 2 mm per step.
constexpr double kCycleSeconds = 1.1;
constexpr int kFramesPerCycle = 132;      // 120 fps, as the CMU clips.
constexpr int kCycles = 4;

struct GridResult {
  int steps = 0;
  double worst_length_error = 0.0;
  double worst_height_error = 0.0;
  double worst_slide = 0.0;
};

GridResult MeasureWalk(const testing::LoadedSkeleton& s, const WalkRig& rig, double length_m, double height_m) {
  const std::vector<double> p = WalkParams(rig, length_m, height_m);
  const Motion m = SynthesizeWalk(rig, p, kCycles, kFramesPerCycle, kFramesPerCycle / kCycleSeconds);
  const auto pos = WorldPositions(s.clip.skeleton, m);
  GaitOptions options;
  options.first_frame = 0;
  const GaitAnalysis g = AnalyzeGait(s.clip.skeleton, s.roles, pos, m.frame_count, m.fps, options);
  GridResult r;
  for (const Step& step : g.steps) {
    ++r.steps;
    r.worst_length_error = std::max(r.worst_length_error, std::abs(step.step_length_m - length_m));
    r.worst_height_error = std::max(r.worst_height_error, std::abs(step.step_height_m - height_m));
  }
  // Slide: horizontal travel, over each planned stance (phase [0, 0.5] of its own cycle), of what the
  // foot stands on: the ankle while the foot pitches toes up or is flat, the toe joint once it rolls
  // over its ball (toes down).
  const int n = rig.joint_count;
  for (int side = 0; side < 2; ++side) {
    const int ankle = rig.roles.side[side].ankle, toe = rig.roles.side[side].toe;
    for (int start = side == 0 ? 0 : kFramesPerCycle / 2; start + kFramesPerCycle / 2 < m.frame_count;
         start += kFramesPerCycle) {
      const Eigen::Vector3d a = pos[size_t(start) * n + size_t(ankle)];
      bool rolled = false;
      Eigen::Vector3d t = Eigen::Vector3d::Zero();
      for (int f = start; f <= start + kFramesPerCycle / 2; ++f) {
        const double pitch = ChannelCurve(p.data(), kChFootPitch, double(f - start) / kFramesPerCycle);
        if (pitch < 0.0 && !rolled) {
          rolled = true;
          t = pos[size_t(f) * n + size_t(toe)];
        }
        const Eigen::Vector3d d = rolled ? Eigen::Vector3d(pos[size_t(f) * n + size_t(toe)] - t)
                                         : Eigen::Vector3d(pos[size_t(f) * n + size_t(ankle)] - a);
        r.worst_slide = std::max(r.worst_slide, std::hypot(d.x(), d.y()));
      }
    }
  }
  return r;
}

void RunGrid(const std::string& fixture) {
  const auto s = LoadBvhSkeleton(FixtureSkeleton(fixture));
  const WalkRig rig = BuildWalkRig(s.clip.skeleton, s.roles);
  double worst_length = 0.0, worst_height = 0.0, worst_slide = 0.0;
  for (double L : {0.4, 0.55, 0.7, 0.85, 1.0, 1.1}) {
    for (double H : {0.03, 0.08, 0.15, 0.25, 0.35}) {
      SCOPED_TRACE(fixture + " L=" + std::to_string(L) + " H=" + std::to_string(H));
      const GridResult r = MeasureWalk(s, rig, L, H);
      // Four cycles have eight heel strikes; the first of each foot has no previous step.
      EXPECT_GE(r.steps, 5);
      EXPECT_LE(r.worst_length_error, kToleranceM);
      EXPECT_LE(r.worst_height_error, kToleranceM);
      EXPECT_LE(r.worst_slide, kMaxSlideM);
      worst_length = std::max(worst_length, r.worst_length_error);
      worst_height = std::max(worst_height, r.worst_height_error);
      worst_slide = std::max(worst_slide, r.worst_slide);
    }
  }
  std::printf("[ geometric truth ] %s (leg %.3f m): worst step length error %.5f m, step height error "
              "%.5f m, stance slide %.2e m\n",
              fixture.c_str(), rig.leg_length_m, worst_length, worst_height, worst_slide);
}

TEST(GeometricTruth, StepLengthAndHeightAreMeasuredBackOnCmuLikeSkeleton) { RunGrid("cmu_like.bvh"); }
TEST(GeometricTruth, StepLengthAndHeightAreMeasuredBackOnMixamoLikeSkeleton) { RunGrid("mixamo_like.bvh"); }
TEST(GeometricTruth, StepLengthAndHeightAreMeasuredBackOnRigifyMetarig) { RunGrid("rigify_metarig.bvh"); }

TEST(GeometricTruth, HoldsOnASharedClipSkeleton) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  const auto s = LoadBvhSkeleton(testing::SharedClip("cmu_07_01_walk.bvh"));
  const WalkRig rig = BuildWalkRig(s.clip.skeleton, s.roles);
  for (double L : {0.4, 0.75, 1.1})
    for (double H : {0.03, 0.35}) {
      SCOPED_TRACE("L=" + std::to_string(L) + " H=" + std::to_string(H));
      const GridResult r = MeasureWalk(s, rig, L, H);
      EXPECT_GE(r.steps, 5);
      EXPECT_LE(r.worst_length_error, kToleranceM);
      EXPECT_LE(r.worst_height_error, kToleranceM);
      EXPECT_LE(r.worst_slide, kMaxSlideM);
    }
}

}  // namespace
}  // namespace walktune
