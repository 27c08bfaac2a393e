#include <gtest/gtest.h>

#include <algorithm>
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

void CheckWalk(const std::string& skeleton, const Scenario& sc) {
  SCOPED_TRACE(skeleton + " / " + sc.name);
  const auto loaded = LoadBvhSkeleton(FixtureSkeleton(skeleton));
  const WalkRig rig = BuildWalkRig(loaded.clip.skeleton, loaded.roles);
  const PathPolyline path = PathPolyline::Build(sc.points);
  PathWalkOptions options;
  options.fps = 60.0;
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
    for (const Scenario& sc : Scenarios()) CheckWalk(skeleton, sc);
}

TEST(PathWalk, ContactsFollowTheCadenceAndTheWalkEndsOnTheLastFootprint) {
  const auto loaded = LoadBvhSkeleton(FixtureSkeleton("cmu_like.bvh"));
  const WalkRig rig = BuildWalkRig(loaded.clip.skeleton, loaded.roles);
  const PathPolyline path = PathPolyline::Build({{0, 0, 0}, {0, 4, 0}});
  PathWalkOptions options;
  options.fps = 30.0;
  options.step_seconds = 0.5;
  const PathWalk walk = SynthesizePathWalk(rig, path, {{0, 0.8, 0.1, 0}}, nullptr, options);
  ASSERT_EQ(walk.footprints.size(), 6u);  // 5 on the path plus the one behind the start.
  for (size_t k = 1; k < walk.footprints.size(); ++k)
    EXPECT_NEAR(walk.footprints[k].contact_seconds, 0.5 * double(k - 1), 1e-12);
  EXPECT_EQ(walk.motion.frame_count, 61);  // 4 steps of 0.5 s at 30 fps, both ends included.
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

}  // namespace
}  // namespace walktune
