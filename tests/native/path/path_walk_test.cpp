#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "../procedure/procedure_fixtures.h"
#include "walktune/error.h"
#include "walktune/path/footstep_planner.h"
#include "walktune/path/path_walk.h"

// The walk along a path, checked through an FK of its own (procedure_fixtures.h): stance joints exactly
// on their footprints, swings clearing the asked-for height, nothing through the ground, no jumps.
namespace walktune {
namespace {

using testing::FixtureSkeleton;
using testing::FixtureSkeletonNames;
using testing::LoadBvhSkeleton;
using testing::WorldPositions;

struct Scenario {
  std::string name;
  std::vector<Eigen::Vector3d> points;
  std::vector<StepSegment> segments;
};

std::vector<Scenario> Scenarios() {
  std::vector<Scenario> out;
  out.push_back({"flat_then_high_steps", {{0, 0, 0}, {0, 6, 0}}, {{0, 0.7, 0.08, 0}, {3.0, 0.5, 0.3, 0}}});
  std::vector<StepSegment> up = {{0, 0.65, 0.08, 0}};
  for (int i = 0; i < 5; ++i) up.push_back({2.0 + 0.3 * i, 0.3, 0.08, 0.16 * (i + 1)});
  up.push_back({3.5, 0.6, 0.08, 0.8});
  out.push_back({"stairs_up", {{0, 0, 0}, {0, 5, 0}}, up});
  std::vector<StepSegment> down = {{0, 0.6, 0.08, 0.8}};
  for (int i = 0; i < 5; ++i) down.push_back({2.0 + 0.3 * i, 0.3, 0.08, 0.8 - 0.16 * (i + 1)});
  down.push_back({3.5, 0.6, 0.08, 0.0});
  out.push_back({"stairs_down", {{0, 0, 0}, {0, 5, 0}}, down});
  std::vector<Eigen::Vector3d> arc;
  for (int i = 0; i <= 90; ++i) {
    const double a = M_PI * i / 90.0;
    arc.emplace_back(2.5 - 2.5 * std::cos(a), 2.5 * std::sin(a), 0.0);  // Turning right.
  }
  out.push_back({"curve", arc, {{0, 0.7, 0.1, 0}}});
  // Turning (the planner rounds the corners; turning steps where there is no room).
  out.push_back({"corner", {{0, 0, 0}, {0, 3, 0}, {-3, 3, 0}}, {{0, 0.7, 0.1, 0}}});
  out.push_back({"u_turn", {{0, 0, 0}, {0, 3, 0}, {0.6, 3, 0}, {0.6, 0, 0}}, {{0, 0.7, 0.1, 0}}});
  out.push_back({"doubles_back", {{0, 0, 0}, {0, 3, 0}, {0, 0.5, 0}}, {{0, 0.7, 0.1, 0}}});
  return out;
}

double Ground(const PathPolyline& path, const FootstepPlan& plan, const Eigen::Vector3d& p) {
  return GroundHeight(path, plan.segments, path.Project(p.head<2>()));
}

void CheckWalk(const std::string& skeleton, const Scenario& sc, WalkEnd ends) {
  SCOPED_TRACE(skeleton + " / " + sc.name + (ends == WalkEnd::kStanding ? " / standing" : " / mid-stride"));
  const auto loaded = LoadBvhSkeleton(FixtureSkeleton(skeleton));
  const WalkRig rig = BuildWalkRig(loaded.clip.skeleton, loaded.roles);
  const PathPolyline path = PathPolyline::Build(sc.points);
  PathWalkOptions options;
  options.fps = 60.0;
  options.start = options.end = ends;
  const PathWalk walk = SynthesizePathWalk(rig, path, sc.segments, nullptr, options);
  const Motion& m = walk.motion;
  const int n = m.joint_count;
  const std::vector<Eigen::Vector3d> P = WorldPositions(loaded.clip.skeleton, m);
  auto at = [&](int frame, int joint) { return P[size_t(frame) * size_t(n) + size_t(joint)]; };
  const int ankle[2] = {loaded.roles.side[0].ankle, loaded.roles.side[1].ankle};
  const int toe[2] = {loaded.roles.side[0].toe, loaded.roles.side[1].toe};
  ASSERT_GE(toe[0], 0);

  // Planted joints sit exactly on their footprints, for a good part of every inner stance.
  const int M = int(walk.footprints.size());
  for (int k = 0; k < M; ++k) {
    const PathWalkFootprint& fp = walk.footprints[size_t(k)];
    const int s = fp.footprint.foot;
    const Eigen::Vector3d planted_ankle = fp.footprint.position + Eigen::Vector3d(0, 0, walk.ankle_height_m[s]);
    const Eigen::Vector3d planted_toe = fp.toe_position + Eigen::Vector3d(0, 0, walk.toe_height_m[s]);
    for (int f = fp.ankle_planted.first; f <= fp.ankle_planted.last; ++f)
      ASSERT_LT((at(f, ankle[s]) - planted_ankle).norm(), 1e-6) << "footprint " << k << " frame " << f;
    for (int f = fp.toe_planted.first; f <= fp.toe_planted.last; ++f)
      ASSERT_LT((at(f, toe[s]) - planted_toe).norm(), 1e-6) << "footprint " << k << " frame " << f;
    if (k >= 1 && k + 2 < M) {
      const int stance = walk.footprints[size_t(k + 2)].contact_frame - fp.contact_frame;  // One stride.
      EXPECT_GE(fp.ankle_planted.last - fp.ankle_planted.first + 1, stance / 6) << "footprint " << k;
      EXPECT_GE(fp.toe_planted.last - fp.toe_planted.first + 1, stance / 6) << "footprint " << k;
      EXPECT_EQ(fp.ankle_planted.first, fp.contact_frame);
      EXPECT_LE(fp.ankle_planted.last, fp.toe_planted.last);  // Heel off before toe off.
    }
  }

  // Swings reach the asked-for apex over the higher footprint; nothing goes through the ground.
  for (const PathWalkSwing& sw : walk.swings) {
    const int s = sw.foot;
    const double top = std::max(walk.footprints[size_t(sw.from_footprint)].footprint.ground_z,
                                walk.footprints[size_t(sw.to_footprint)].footprint.ground_z);
    double apex = -1e9;
    for (int f = sw.start_frame; f <= sw.end_frame; ++f) apex = std::max(apex, at(f, ankle[s]).z());
    EXPECT_GE(apex - walk.ankle_height_m[s] - top, sw.clearance_m - 0.005) << "swing to " << sw.to_footprint;
  }
  double worst_penetration = 0.0, worst_jump = 0.0, worst_off_path = 0.0, closest_ankles = 1e9;
  for (int f = 0; f < m.frame_count; ++f) {
    closest_ankles = std::min(closest_ankles, (at(f, ankle[0]) - at(f, ankle[1])).head<2>().norm());
    for (int s = 0; s < 2; ++s) {
      worst_penetration = std::max(
          worst_penetration, Ground(path, walk.plan, at(f, ankle[s])) + walk.ankle_height_m[s] - at(f, ankle[s]).z());
      worst_penetration =
          std::max(worst_penetration, Ground(path, walk.plan, at(f, toe[s])) + walk.toe_height_m[s] - at(f, toe[s]).z());
    }
    if (f > 0)
      for (int j = 0; j < n; ++j) worst_jump = std::max(worst_jump, (at(f, j) - at(f - 1, j)).norm());
    // The pelvis stays near the body's trajectory (the path with its corners rounded).
    const Eigen::Vector3d pelvis = at(f, loaded.roles.pelvis);
    double off = 1e9;
    for (double d = -1.0; d <= walk.plan.trajectory.length() + 1.0; d += 0.01)
      off = std::min(off, (walk.plan.trajectory.At(d).position.head<2>() - pelvis.head<2>()).norm());
    worst_off_path = std::max(worst_off_path, off);
  }
  EXPECT_LT(worst_penetration, 0.005);
  EXPECT_LT(worst_jump, 0.1);  // 6 m/s at 60 fps: a swinging hand, not a jump.
  EXPECT_LT(worst_off_path, 0.15);
  // The feet pass each other beside, not through, each other: through turns as walking straight
  // (where the ankles come within about 0.75 of a step width).
  double narrowest = 1e9;
  for (const SegmentPlan& seg : walk.plan.segments) narrowest = std::min(narrowest, seg.step_width_m);
  EXPECT_GT(closest_ankles, 0.5 * narrowest);
}

TEST(PathWalk, StanceClearanceAndGroundOnEveryFixtureSkeleton) {
  for (const std::string& skeleton : FixtureSkeletonNames())
    for (const Scenario& sc : Scenarios())
      for (WalkEnd ends : {WalkEnd::kStanding, WalkEnd::kMidStride}) CheckWalk(skeleton, sc, ends);
}

TEST(PathWalk, ContactsFollowTheCadenceAndTheWalkEndsOnTheLastFootprint) {
  const auto loaded = LoadBvhSkeleton(FixtureSkeleton("cmu_like.bvh"));
  const WalkRig rig = BuildWalkRig(loaded.clip.skeleton, loaded.roles);
  const PathPolyline path = PathPolyline::Build({{0, 0, 0}, {0, 4, 0}});
  PathWalkOptions options;
  options.fps = 30.0;
  options.step_seconds = 0.5;
  options.start = options.end = WalkEnd::kMidStride;
  const PathWalk walk = SynthesizePathWalk(rig, path, {{0, 0.8, 0.1, 0}}, nullptr, options);
  ASSERT_EQ(walk.footprints.size(), 6u);  // 5 on the path plus the one behind the start.
  for (size_t k = 1; k < walk.footprints.size(); ++k)
    EXPECT_NEAR(walk.footprints[k].contact_seconds, 0.5 * double(k - 1), 1e-12);
  EXPECT_EQ(walk.motion.frame_count, 61);  // 4 steps of 0.5 s at 30 fps, both ends included.
  // Standing: 4 m hold 0.5 + 0.75 + 3 full + 0.75 + 0.5 steps = 5.5 steps of 0.727 m (the nearest to
  // 0.8), then the closing step: 8 steps of 0.5 s from the first contact to the closing foot's.
  options.start = options.end = WalkEnd::kStanding;
  const PathWalk standing = SynthesizePathWalk(rig, path, {{0, 0.8, 0.1, 0}}, nullptr, options);
  ASSERT_EQ(standing.footprints.size(), 10u);
  EXPECT_NEAR(standing.plan.segments[0].step_length_m, 4.0 / 5.5, 1e-12);
  EXPECT_NEAR(standing.footprints.back().contact_seconds, 4.0, 1e-12);
  EXPECT_EQ(standing.motion.frame_count, 121);
  EXPECT_NEAR(StepSeconds(0.85, 0.1, 0.0), 0.55, 1e-12);
  EXPECT_GT(StepSeconds(0.85, 0.3, 0.0), StepSeconds(0.85, 0.1, 0.0));
  EXPECT_GT(StepSeconds(0.85, 0.1, 0.17), StepSeconds(0.85, 0.1, 0.0));
}

TEST(PathWalk, RefusesBadOptions) {
  const auto loaded = LoadBvhSkeleton(FixtureSkeleton("cmu_like.bvh"));
  const WalkRig rig = BuildWalkRig(loaded.clip.skeleton, loaded.roles);
  const PathPolyline path = PathPolyline::Build({{0, 0, 0}, {0, 4, 0}});
  PathWalkOptions options;
  options.fps = 0.0;
  EXPECT_THROW(SynthesizePathWalk(rig, path, {{0, 0.8, 0.1, 0}}, nullptr, options), Error);
  options.fps = 30.0;
  options.step_seconds = -1.0;
  EXPECT_THROW(SynthesizePathWalk(rig, path, {{0, 0.8, 0.1, 0}}, nullptr, options), Error);
}

// World positions of every joint of a walk, frame-major.
struct Evaluated {
  std::vector<Eigen::Vector3d> p;
  int joints = 0;
  const Eigen::Vector3d& at(int frame, int joint) const { return p[size_t(frame) * size_t(joints) + size_t(joint)]; }
  double Speed(int a, int b, double fps) const {  // Largest joint speed between frames a and b.
    double v = 0.0;
    for (int j = 0; j < joints; ++j) v = std::max(v, (at(b, j) - at(a, j)).norm() * fps / std::abs(b - a));
    return v;
  }
};

TEST(PathWalk, StandingEndsStartAndStopAtRestWithTheFeetSideBySide) {
  std::vector<Eigen::Vector3d> arc;
  for (int i = 0; i <= 60; ++i) arc.emplace_back(3.0 - 3.0 * std::cos(M_PI / 2 * i / 60.0), 3.0 * std::sin(M_PI / 2 * i / 60.0), 0.0);
  for (const std::string& skeleton : FixtureSkeletonNames()) {
    SCOPED_TRACE(skeleton);
    const auto loaded = LoadBvhSkeleton(FixtureSkeleton(skeleton));
    const WalkRig rig = BuildWalkRig(loaded.clip.skeleton, loaded.roles);
    const PathPolyline path = PathPolyline::Build(arc);
    PathWalkOptions options;
    options.fps = 30.0;
    const PathWalk walk = SynthesizePathWalk(rig, path, {{0, 0.7, 0.08, 0}, {2.0, 0.55, 0.2, 0}}, nullptr, options);
    const Evaluated e{WorldPositions(loaded.clip.skeleton, walk.motion), walk.motion.joint_count};
    const int last = walk.motion.frame_count - 1;
    const int M = int(walk.footprints.size());
    const int ankle[2] = {loaded.roles.side[0].ankle, loaded.roles.side[1].ankle};
    for (const auto& [frame, a, b] : {std::array<int, 3>{0, 0, 1}, std::array<int, 3>{last, M - 2, M - 1}}) {
      SCOPED_TRACE("frame " + std::to_string(frame));
      const Footprint& fa = walk.footprints[size_t(a)].footprint;
      const Footprint& fb = walk.footprints[size_t(b)].footprint;
      // Side by side, each ankle exactly on its footprint, the pelvis over their midpoint.
      EXPECT_NEAR(fa.arc_m, fb.arc_m, 1e-9);
      EXPECT_NEAR(AngleDifference(fa.heading_rad, fb.heading_rad), 0.0, 1e-9);
      for (const Footprint* f : {&fa, &fb}) {
        const Eigen::Vector3d planted = f->position + Eigen::Vector3d(0, 0, walk.ankle_height_m[f->foot]);
        EXPECT_LT((e.at(frame, ankle[f->foot]) - planted).norm(), 1e-6);
      }
      const Eigen::Vector2d middle = 0.5 * (fa.position + fb.position).head<2>();
      EXPECT_LT((e.at(frame, loaded.roles.pelvis).head<2>() - middle).norm(), 0.03);
      EXPECT_TRUE(walk.footprints[size_t(a)].ankle_planted.first <= frame &&
                  frame <= walk.footprints[size_t(a)].ankle_planted.last);
    }
    // Every joint at rest on the first and last frames.
    EXPECT_LT(e.Speed(0, 1, options.fps), 0.05);
    EXPECT_LT(e.Speed(last - 1, last, options.fps), 0.05);
    // The full gait within two steps: the third step on is the segment's own length.
    EXPECT_NEAR(walk.steps[2].step_length_m, walk.plan.segments[0].step_length_m, 1e-9);
    EXPECT_LT(walk.steps[0].step_length_m, walk.steps[1].step_length_m);
    EXPECT_LT(walk.steps[1].step_length_m, walk.steps[2].step_length_m);

    // Holds repeat the standing pose; the walk itself is unchanged, only later.
    options.hold_start_frames = 7;
    options.hold_end_frames = 5;
    const PathWalk held = SynthesizePathWalk(rig, path, {{0, 0.7, 0.08, 0}, {2.0, 0.55, 0.2, 0}}, nullptr, options);
    ASSERT_EQ(held.motion.frame_count, walk.motion.frame_count + 12);
    const Evaluated h{WorldPositions(loaded.clip.skeleton, held.motion), held.motion.joint_count};
    for (int f = 0; f < held.motion.frame_count; ++f) {
      const int w = std::clamp(f - 7, 0, last);
      for (int j = 0; j < e.joints; ++j) ASSERT_LT((h.at(f, j) - e.at(w, j)).norm(), 1e-9) << f << " " << j;
    }
    for (int k = 0; k < M; ++k)
      EXPECT_EQ(held.footprints[size_t(k)].contact_frame, walk.footprints[size_t(k)].contact_frame + 7);
    EXPECT_EQ(held.footprints[1].ankle_planted.first, 0);
    EXPECT_EQ(held.footprints[size_t(M - 1)].ankle_planted.last, held.motion.frame_count - 1);
  }
}

TEST(PathWalk, HoldsNeedAStandingEnd) {
  const auto loaded = LoadBvhSkeleton(FixtureSkeleton("cmu_like.bvh"));
  const WalkRig rig = BuildWalkRig(loaded.clip.skeleton, loaded.roles);
  const PathPolyline path = PathPolyline::Build({{0, 0, 0}, {0, 4, 0}});
  PathWalkOptions options;
  options.hold_start_frames = -1;
  EXPECT_THROW(SynthesizePathWalk(rig, path, {{0, 0.8, 0.1, 0}}, nullptr, options), Error);
  options.hold_start_frames = 3;
  options.start = WalkEnd::kMidStride;
  EXPECT_THROW(SynthesizePathWalk(rig, path, {{0, 0.8, 0.1, 0}}, nullptr, options), Error);
  options.start = WalkEnd::kStanding;
  options.end = WalkEnd::kMidStride;
  options.hold_end_frames = 2;
  EXPECT_THROW(SynthesizePathWalk(rig, path, {{0, 0.8, 0.1, 0}}, nullptr, options), Error);
  options.hold_end_frames = 0;
  const PathWalk walk = SynthesizePathWalk(rig, path, {{0, 0.8, 0.1, 0}}, nullptr, options);
  EXPECT_NE(walk.footprints[0].footprint.arc_m, walk.footprints[2].footprint.arc_m);
  EXPECT_NEAR(walk.footprints[0].footprint.arc_m, walk.footprints[1].footprint.arc_m, 1e-12);
}

}  // namespace
}  // namespace walktune
