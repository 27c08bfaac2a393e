// Gait measures on hand-made trajectories: the walk procedure relies on step length, step height and
// rise being measured exactly, so these tests compare to 1e-9.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "synthetic_walk.h"
#include "walktune/error.h"
#include "walktune/gait/foot_contact_job.h"
#include "walktune/gait/gait_analysis.h"

namespace walktune {
namespace {

using testing::SyntheticWalk;

constexpr double kExact = 1e-9;

GaitAnalysis Analyze(const SyntheticWalk& w, const std::vector<Eigen::Vector3d>& positions,
                     GaitOptions options = {}) {
  options.first_frame = 0;
  return AnalyzeGait(testing::SyntheticSkeleton(), testing::SyntheticRoles(), positions,
                     w.FrameCount(), w.fps, options);
}

// Contacts of one foot, in order.
std::vector<FootContact> Of(const GaitAnalysis& g, Side side) {
  std::vector<FootContact> out;
  for (const FootContact& c : g.contacts)
    if (c.foot == side) out.push_back(c);
  return out;
}

TEST(GaitSynthetic, RestGeometry) {
  const Skeleton s = testing::SyntheticSkeleton();
  const RoleMap r = testing::SyntheticRoles();
  EXPECT_NEAR(LegLength(s, r), testing::kLegLength, kExact);
  EXPECT_NEAR(RestAnkleHeight(s, r.limb(Side::kLeft)), testing::kRestAnkleHeight, kExact);
  EXPECT_NEAR(RestAnkleHeight(s, r.limb(Side::kRight)), testing::kRestAnkleHeight, kExact);
}

TEST(GaitSynthetic, FlatWalkContactsAndExactMeasures) {
  SyntheticWalk w;
  const std::vector<Eigen::Vector3d> pos = w.Positions();
  const GaitAnalysis g = Analyze(w, pos);

  // Every plant is found once, starting on its designed frame (the first swing frame leaves the
  // ground by less than the plant speed and height, so a plant may be a frame longer at its end).
  const std::vector<FootContact> left = Of(g, Side::kLeft), right = Of(g, Side::kRight);
  ASSERT_EQ(left.size(), 4u);
  ASSERT_EQ(right.size(), 5u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(left[size_t(k)].start_frame, w.PlantStart(2 * k), 1) << "left plant " << k;
    // The last plant of each foot lasts to the end of the clip.
    const int end = k == 3 ? w.FrameCount() - 1 : w.PlantEnd(2 * k);
    EXPECT_NEAR(left[size_t(k)].end_frame, end, 1) << "left plant " << k;
    const Eigen::Vector3d ground = w.Footprint(2 * k);
    EXPECT_NEAR((left[size_t(k)].position - ground).norm(), 0.0, kExact) << "left plant " << k;
  }
  for (int k = 0; k < 5; ++k) {
    const int i = 2 * k - 1;
    EXPECT_NEAR(right[size_t(k)].start_frame, w.PlantStart(i), 1) << "right plant " << i;
    EXPECT_NEAR((right[size_t(k)].position - w.Footprint(i)).norm(), 0.0, kExact) << "right plant " << i;
  }

  // Steps: every plant after the first of each foot (7 of the 9).
  ASSERT_EQ(g.steps.size(), 7u);
  for (size_t k = 0; k < g.steps.size(); ++k) {
    const Step& s = g.steps[k];
    EXPECT_EQ(s.foot, k % 2 == 0 ? Side::kRight : Side::kLeft);
    EXPECT_NEAR(s.contact_frame, w.PlantStart(int(k) + 1), 1);
    EXPECT_NEAR(s.step_length_m, w.step_length, kExact) << "step " << k;
    EXPECT_NEAR(s.step_height_m, w.swing_height, kExact) << "step " << k;
    EXPECT_NEAR(s.rise_m, 0.0, kExact) << "step " << k;
  }

  // Cycles: L0-L2, L2-L4, L4-L6 and R1-R3, R3-R5, R5-R7. The right foot's first plant starts on
  // frame 0 together with the left one, so no left plant lies between it and R1, and it does not
  // count as between L0 and L2.
  ASSERT_EQ(g.cycles.size(), 6u);
  for (const GaitCycle& c : g.cycles) EXPECT_NEAR(c.end_frame - c.start_frame, w.Cycle(), 1);

  EXPECT_NEAR((g.direction - w.Forward()).norm(), 0.0, kExact);
  EXPECT_NEAR(g.speed_mps, 2.0 * w.step_length / (w.Cycle() / w.fps), kExact);
  EXPECT_NEAR(g.leg_length_m, testing::kLegLength, kExact);
}

TEST(GaitSynthetic, StairsMeasureRiseAndClearanceAboveTheGroundLeft) {
  SyntheticWalk w;
  w.ground_rise = 0.17;
  w.step_length = 0.3;
  w.swing_height = 0.12;
  w.heading = -2.0;
  const std::vector<Eigen::Vector3d> pos = w.Positions();
  const GaitAnalysis g = Analyze(w, pos);
  ASSERT_EQ(g.steps.size(), 7u);
  for (size_t k = 0; k < g.steps.size(); ++k) {
    const Step& s = g.steps[k];
    const int plant = int(k) + 1;
    EXPECT_NEAR(s.step_length_m, w.step_length, kExact) << "step " << k;
    EXPECT_NEAR(s.rise_m, 2.0 * w.ground_rise, kExact) << "step " << k;
    // Expected clearance straight from the definition: the apex of the generated ankle height over
    // the swing frames, above the stance ankle height on the ground the foot left.
    const int foot = plant % 2 == 0 ? 0 : 1;
    double apex = -1e9;
    for (int f = w.PlantEnd(plant - 2) + 1; f < w.PlantStart(plant); ++f)
      apex = std::max(apex, w.Ankle(foot, f).z());
    const double left_ground = w.Footprint(plant - 2).z();
    EXPECT_NEAR(s.step_height_m, apex - (left_ground + testing::kRestAnkleHeight), kExact)
        << "step " << k;
  }
}

TEST(GaitSynthetic, StepLengthUsesTheLocalDirectionOfTravel) {
  // The same walk, then turned: the second half runs along another heading. Step lengths stay the
  // designed ones although the clip's mean direction is neither heading.
  SyntheticWalk a;
  a.steps = 12;
  std::vector<Eigen::Vector3d> pos = a.Positions();
  // Turn on the left foot's plant 6: from the frame after the right foot's plant 5 ends, everything
  // is rotated about that planted ankle, so the plant stays put and the path bends there.
  const int turn_frame = a.PlantEnd(5) + 1;
  const Eigen::AngleAxisd turn(1.2, Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d p0(a.Footprint(6).x(), a.Footprint(6).y(), 0);
  for (int f = turn_frame; f < a.FrameCount(); ++f)
    for (int j = 0; j < testing::kJointCount; ++j) {
      Eigen::Vector3d& p = pos[size_t(f) * testing::kJointCount + j];
      p = p0 + turn * (p - p0);
    }
  GaitOptions o;
  const GaitAnalysis g = Analyze(a, pos, o);
  int checked = 0;
  for (const Step& s : g.steps) {
    // Steps whose two contacts both lie on one side of the turn.
    const bool before = s.contact_frame + a.stance <= turn_frame;
    const bool after = s.contact_frame - a.Cycle() / 2 >= turn_frame;
    if (!before && !after) continue;
    EXPECT_NEAR(s.step_length_m, a.step_length, kExact) << "step at " << s.contact_frame;
    ++checked;
  }
  EXPECT_GE(checked, 8);
}

TEST(GaitSynthetic, FirstMotionFrameFromPositionsSkipsAnAbruptLeadingPose) {
  SyntheticWalk w;
  std::vector<Eigen::Vector3d> pos = w.Positions();
  EXPECT_EQ(DetectFirstMotionFrame(pos, testing::kJointCount, w.FrameCount(), w.fps), 0);
  // A T-pose-like frame in front: the same root, legs and arms elsewhere by half a metre.
  std::vector<Eigen::Vector3d> with_pose(pos.begin(), pos.begin() + testing::kJointCount);
  for (int j = 1; j < testing::kJointCount; ++j) with_pose[size_t(j)] += Eigen::Vector3d(0.5, 0, 0.2);
  with_pose.insert(with_pose.end(), pos.begin(), pos.end());
  EXPECT_EQ(DetectFirstMotionFrame(with_pose, testing::kJointCount, w.FrameCount() + 1, w.fps), 1);
  // Analysis detects it too when asked to.
  GaitOptions o;
  o.first_frame = -1;
  const GaitAnalysis g = AnalyzeGait(testing::SyntheticSkeleton(), testing::SyntheticRoles(),
                                     with_pose, w.FrameCount() + 1, w.fps, o);
  EXPECT_EQ(g.first_frame, 1);
}

Motion SmoothMotion(int frames, int joints) {
  Motion m;
  m.frame_count = frames;
  m.joint_count = joints;
  m.fps = 120;
  for (int f = 0; f < frames; ++f)
    for (int j = 0; j < joints; ++j) {
      m.translations.push_back(Eigen::Vector3d(0, 0.01 * f, 0.9));
      m.rotations.push_back(Eigen::Quaterniond(Eigen::AngleAxisd(0.2 + 0.01 * std::sin(0.1 * f + j),
                                                                 Eigen::Vector3d::UnitX())));
    }
  return m;
}

TEST(GaitSynthetic, FirstMotionFrameFromRotations) {
  const Skeleton s = testing::SyntheticSkeleton();
  const int n = testing::kJointCount;
  Motion m = SmoothMotion(50, n);
  EXPECT_EQ(DetectFirstMotionFrame(s, m), 0);
  // Frame 0: a T-pose (large rotations), frame 1: an empty frame (all identity), as in
  // cmu_07_12_brisk_walk.bvh.
  for (int j = 0; j < n; ++j) {
    m.rotations[size_t(j)] = Eigen::Quaterniond(Eigen::AngleAxisd(1.5, Eigen::Vector3d::UnitZ()));
    m.rotations[size_t(n + j)] = Eigen::Quaterniond::Identity();
  }
  EXPECT_EQ(DetectFirstMotionFrame(s, m), 2);
  // Arrays that do not hold frame_count x joint_count entries are refused, not read past.
  Motion short_motion = m;
  short_motion.rotations.pop_back();
  EXPECT_THROW(DetectFirstMotionFrame(s, short_motion), Error);
}

TEST(GaitSynthetic, InvalidInputIsRejectedWithAMessage) {
  SyntheticWalk w;
  const std::vector<Eigen::Vector3d> pos = w.Positions();
  const Skeleton s = testing::SyntheticSkeleton();
  RoleMap r = testing::SyntheticRoles();
  GaitOptions o;
  o.first_frame = 0;

  EXPECT_THROW(AnalyzeGait(s, r, pos, w.FrameCount() + 1, w.fps, o), Error);
  EXPECT_THROW(AnalyzeGait(s, r, pos, w.FrameCount(), 0.0, o), Error);
  RoleMap no_ankle = r;
  no_ankle.side[1].ankle = -1;
  try {
    AnalyzeGait(s, no_ankle, pos, w.FrameCount(), w.fps, o);
    ADD_FAILURE() << "missing ankle role accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("R ankle"), std::string::npos) << e.what();
  }
  RoleMap no_pelvis = r;
  no_pelvis.pelvis = 99;
  EXPECT_THROW(AnalyzeGait(s, no_pelvis, pos, w.FrameCount(), w.fps, o), Error);
  GaitOptions bad = o;
  bad.contact_speed_mps = 0.0;
  EXPECT_THROW(AnalyzeGait(s, r, pos, w.FrameCount(), w.fps, bad), Error);
  bad = o;
  bad.first_frame = w.FrameCount();
  EXPECT_THROW(AnalyzeGait(s, r, pos, w.FrameCount(), w.fps, bad), Error);
  Skeleton broken = s;
  broken.parents[2] = 5;
  EXPECT_THROW(LegLength(broken, r), Error);

  std::vector<FootContact> out;
  FootContactJob job;
  job.positions = pos.data();
  job.joint_count = testing::kJointCount;
  job.frame_count = w.FrameCount();
  job.fps = w.fps;
  job.ankle = testing::kLAnkle;
  job.toe = testing::kLToe;
  job.out_contacts = &out;
  EXPECT_TRUE(job.Validate());
  FootContactJob j2 = job;
  j2.positions = nullptr;
  EXPECT_FALSE(j2.Validate());
  EXPECT_FALSE(j2.Run());
  j2 = job;
  j2.out_contacts = nullptr;
  EXPECT_FALSE(j2.Validate());
  j2 = job;
  j2.ankle = testing::kJointCount;
  EXPECT_FALSE(j2.Validate());
  j2 = job;
  j2.fps = -1;
  EXPECT_FALSE(j2.Validate());
  j2 = job;
  j2.first_frame = w.FrameCount();
  EXPECT_FALSE(j2.Validate());
  j2 = job;
  j2.options.min_contact_seconds = -1;
  EXPECT_FALSE(j2.Validate());
  EXPECT_TRUE(out.empty());
  EXPECT_TRUE(job.Run());
  EXPECT_EQ(out.size(), 4u);
}

}  // namespace
}  // namespace walktune
