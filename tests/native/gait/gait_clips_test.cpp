// Gait analysis on all 22 shared CMU clips (skipped when ../shared/mocap/ is absent).

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include "clip_fixture.h"
#include "walktune/gait/gait_analysis.h"

namespace walktune {
namespace {

using testing::LoadedClip;
using testing::LoadSharedClip;
using testing::SharedClipNames;

constexpr double kPi = 3.14159265358979323846;

// Clips where short steps are allowed, and only for the reasons below. Everywhere else (the flat,
// straight walks of subjects 2, 5, 7 and 8 and the short terrain take 03_01) every step must be
// 0.3-1.3 m. The subject-3 long takes loop round the terrain blocks (sharp turns at the corners);
// 143_16 walks out, turns round and walks back; 143_17 climbs a two-step stair, stands and turns on
// the platform, steps down, and steps up and over again (SOURCES.md of the shared folder).
const std::set<std::string> kClipsWithTurnsStandsOrObstacles = {
    "cmu_03_03_walk_uneven_terrain.bvh", "cmu_03_04_walk_uneven_terrain.bvh",
    "cmu_143_16_walk_and_step_over.bvh", "cmu_143_17_walk_up_stairs_and_over.bvh"};

// Why a step may be shorter than 0.3 m, decided from the motion around its heel strike c:
//  - "stands":  the pelvis's mean horizontal speed over [c - 0.5 s, c] or over [c, c + 0.5 s] is below
//               0.2 m/s (the subject comes to a stand or starts from one; normal walking is >= 0.6);
//  - "turns":   the pelvis heading (the hip-to-hip line) sweeps more than 30 degrees within
//               c +- 0.5 s (straight walking sways it by 10-16 degrees);
//  - "steps over/up": the step's own clearance is above 0.3 m (an obstacle or a tall stair; a normal
//               swing clears 0.1-0.2 m).
// Returns "" when none applies.
std::string ShortStepReason(const LoadedClip& c, const GaitAnalysis& g, const Step& s) {
  const int w = int(std::lround(0.5 * c.fps));
  const int f0 = std::max(g.first_frame, s.contact_frame - w);
  const int f1 = std::min(c.frames - 1, s.contact_frame + w);
  auto horizontal = [](Eigen::Vector3d v) {
    v.z() = 0;
    return v;
  };
  auto mean_speed = [&](int a, int b) {
    double path = 0.0;
    for (int f = a + 1; f <= b; ++f)
      path += horizontal(c.At(f, c.roles.pelvis) - c.At(f - 1, c.roles.pelvis)).norm();
    return b > a ? path * c.fps / (b - a) : 0.0;
  };
  if (mean_speed(f0, s.contact_frame) < 0.2 || mean_speed(s.contact_frame, f1) < 0.2) return "stands";
  const int lh = c.roles.limb(Side::kLeft).hip, rh = c.roles.limb(Side::kRight).hip;
  auto heading = [&](int f) {
    const Eigen::Vector3d d = c.At(f, lh) - c.At(f, rh);
    return std::atan2(d.y(), d.x());
  };
  double acc = 0.0, lo = 0.0, hi = 0.0, prev = heading(f0);
  for (int f = f0 + 1; f <= f1; ++f) {
    const double h = heading(f);
    acc += std::remainder(h - prev, 2 * kPi);
    prev = h;
    lo = std::min(lo, acc);
    hi = std::max(hi, acc);
  }
  if ((hi - lo) * 180.0 / kPi > 30.0) return "turns";
  if (s.step_height_m > 0.3) return "steps over/up";
  return "";
}

class GaitClips : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { WALKTUNE_REQUIRE_SHARED_MOCAP(); }
};

TEST_P(GaitClips, FirstMotionFrameSkipsTheTPoseAndEmptyFrames) {
  const LoadedClip c = LoadSharedClip(GetParam());
  // Frame 0 is the converter's T-pose; cmu_07_12_brisk_walk.bvh also has an all-zero frame 1.
  const int expected = GetParam() == "cmu_07_12_brisk_walk.bvh" ? 2 : 1;
  EXPECT_EQ(DetectFirstMotionFrame(c.clip.skeleton, c.clip.motion), expected);
  EXPECT_EQ(DetectFirstMotionFrame(c.positions, c.joints, c.frames, c.fps), expected);
}

TEST_P(GaitClips, StepLengthsAndStepCountMatchTheWalking) {
  const LoadedClip c = LoadSharedClip(GetParam());
  const auto t0 = std::chrono::steady_clock::now();
  const GaitAnalysis g = AnalyzeGait(c.clip.skeleton, c.roles, c.positions, c.frames, c.fps);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  double lo = 1e9, hi = -1e9;
  int exceptions = 0;
  const bool may_have_exceptions = kClipsWithTurnsStandsOrObstacles.count(GetParam()) > 0;
  for (const Step& s : g.steps) {
    lo = std::min(lo, s.step_length_m);
    hi = std::max(hi, s.step_length_m);
    EXPECT_LE(s.step_length_m, 1.3) << "step at frame " << s.contact_frame;
    if (s.step_length_m >= 0.3) continue;
    const std::string why = ShortStepReason(c, g, s);
    std::printf("  %s: short step %s at frame %d, %.3f m (height %.3f, rise %.3f): %s\n",
                GetParam().c_str(), SideName(s.foot), s.contact_frame, s.step_length_m,
                s.step_height_m, s.rise_m, why.empty() ? "NO REASON" : why.c_str());
    EXPECT_TRUE(may_have_exceptions && !why.empty())
        << "step at frame " << s.contact_frame << " is " << s.step_length_m
        << " m and the subject neither stands, turns nor steps over anything there";
    ++exceptions;
  }
  EXPECT_GE(lo, -0.1) << "a step went backwards by more than 10 cm";
  // Clearance and rise: on the flat walks a swing clears 3-35 cm and plants stay level (CMU floors
  // drift by about 5 cm over a clip); anywhere the ankle never clears more than the 0.8 m obstacle.
  const bool flat = GetParam().find("_03_") == std::string::npos && !may_have_exceptions;
  for (const Step& s : g.steps) {
    EXPECT_LT(s.step_height_m, 0.9) << "step at frame " << s.contact_frame;
    if (!flat) continue;
    EXPECT_GT(s.step_height_m, 0.03) << "step at frame " << s.contact_frame;
    EXPECT_LT(s.step_height_m, 0.35) << "step at frame " << s.contact_frame;
    EXPECT_LT(std::abs(s.rise_m), 0.08) << "step at frame " << s.contact_frame;
  }
  std::printf("  %s: %zu contacts, %zu steps (%.3f..%.3f m, %d short with a reason), %zu cycles, "
              "%.2f m/s, analysis %.2f ms for %d frames\n",
              GetParam().c_str(), g.contacts.size(), g.steps.size(), lo, hi, exceptions,
              g.cycles.size(), g.speed_mps, ms, c.frames);

  // The number of plants matches the walking, counted independently of the detector: per foot, the
  // swings (runs of smoothed horizontal ankle speed above 0.6 m/s, gaps under 60 ms bridged, at least
  // 0.1 s long unless cut by the clip's start) that land before the last frames each end in exactly
  // one detected heel strike after the first frame.
  const int tail = int(std::lround(0.06 * c.fps)) + 2;  // A landing needs a plant's length to show.
  for (Side side : {Side::kLeft, Side::kRight}) {
    const std::vector<double> v = testing::AnkleSpeed(c, c.roles.limb(side).ankle, g.first_frame);
    const int m = int(v.size());
    const int gap = int(std::lround(0.06 * c.fps)), min_len = int(std::lround(0.1 * c.fps));
    int swings = 0;
    for (int i = 0; i < m;) {
      if (v[size_t(i)] <= 0.6) {
        ++i;
        continue;
      }
      int j = i;
      for (;;) {
        while (j + 1 < m && v[size_t(j + 1)] > 0.6) ++j;
        int k = j + 1;
        while (k < m && k - j <= gap && v[size_t(k)] <= 0.6) ++k;
        if (k < m && k - j <= gap && v[size_t(k)] > 0.6) {
          j = k;
          continue;
        }
        break;
      }
      const bool long_enough = j - i + 1 >= min_len || i == 0;
      if (long_enough && g.first_frame + j < c.frames - 1 - tail) ++swings;
      i = j + 1;
    }
    int strikes = 0;
    for (const FootContact& f : g.contacts)
      if (f.foot == side && f.start_frame > g.first_frame && f.start_frame <= c.frames - 1 - tail)
        ++strikes;
    EXPECT_EQ(strikes, swings) << SideName(side) << " foot: heel strikes vs swings that land";
  }

  // Every step ends on a contact, and all but the first plant of each foot make a step.
  int first_plants = 0;
  std::set<int> starts;
  for (Side side : {Side::kLeft, Side::kRight})
    for (const FootContact& f : g.contacts)
      if (f.foot == side) {
        ++first_plants;
        break;
      }
  for (const FootContact& f : g.contacts) starts.insert(f.start_frame);
  for (const Step& s : g.steps) EXPECT_TRUE(starts.count(s.contact_frame)) << s.contact_frame;
  EXPECT_LE(g.steps.size(), g.contacts.size() - size_t(first_plants));
  EXPECT_GE(g.steps.size() + 1, g.contacts.size() - size_t(first_plants));

  // Walking speed is a walker's; the straight walks go along the file's +Z, the core's -Y.
  EXPECT_GT(g.speed_mps, 0.2);
  EXPECT_LT(g.speed_mps, 2.2);
  EXPECT_NEAR(g.direction.norm(), 1.0, 1e-12);
  if (!may_have_exceptions && GetParam().find("_03_") == std::string::npos)
    EXPECT_LT(g.direction.y(), -0.95) << "straight walk not along -Y";
  EXPECT_GT(g.leg_length_m, 0.6);
  EXPECT_LT(g.leg_length_m, 1.1);
}

INSTANTIATE_TEST_SUITE_P(Shared, GaitClips, ::testing::ValuesIn(SharedClipNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string n = info.param.substr(0, info.param.size() - 4);
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

TEST(GaitClipsTiming, LongestClip) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  // The longest clip, analysed 20 times; reported, not asserted (timings belong to benchmarks).
  const LoadedClip c = LoadSharedClip("cmu_03_04_walk_uneven_terrain.bvh");
  double best = 1e9;
  for (int i = 0; i < 20; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const GaitAnalysis g = AnalyzeGait(c.clip.skeleton, c.roles, c.positions, c.frames, c.fps);
    best = std::min(best, std::chrono::duration<double, std::milli>(
                              std::chrono::steady_clock::now() - t0).count());
    ASSERT_FALSE(g.contacts.empty());
  }
  std::printf("  AnalyzeGait on cmu_03_04_walk_uneven_terrain.bvh (%d frames): best of 20 %.2f ms\n",
              c.frames, best);
  RecordProperty("analyze_ms_best_of_20", std::to_string(best));
}

}  // namespace
}  // namespace walktune
