#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "../procedure/procedure_fixtures.h"
#include "walktune/error.h"
#include "walktune/path/footstep_planner.h"
#include "walktune/path/ground_surface.h"
#include "walktune/path/path_walk.h"

// The walk on a ground from the scene: a flat mesh changes nothing, a staircase the segments do not
// know about is climbed with every sole on its tread, nothing through a riser and every swing over the
// geometry by the margin, and a slope pitches the planted foot.
namespace walktune {
namespace {

using testing::FixtureSkeleton;
using testing::FixtureSkeletonNames;
using testing::LoadBvhSkeleton;
using testing::WorldPositions;

// Boxes standing on a floor, as one mesh (tops, risers and the floor).
struct MeshBuilder {
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<int, 3>> t;
  void Quad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
    const int n = int(v.size());
    v.insert(v.end(), {a, b, c, d});
    t.push_back({n, n + 1, n + 2});
    t.push_back({n, n + 2, n + 3});
  }
  void Box(double x0, double x1, double y0, double y1, double z) {
    Quad({x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z});
    Quad({x0, y0, 0}, {x1, y0, 0}, {x1, y0, z}, {x0, y0, z});  // Riser facing -Y.
    Quad({x0, y1, 0}, {x1, y1, 0}, {x1, y1, z}, {x0, y1, z});
  }
};

// A floor from y = -2 to 7 and four steps of 0.12 m on 0.35 m treads from y = 2, then a landing.
GroundSurface Staircase() {
  MeshBuilder m;
  m.Quad({-2, -2, 0}, {2, -2, 0}, {2, 7, 0}, {-2, 7, 0});
  for (int i = 0; i < 4; ++i) m.Box(-1, 1, 2.0 + 0.35 * i, 7.0, 0.12 * (i + 1));
  return GroundSurface::FromMesh(m.v, m.t, "staircase");
}

struct Walked {
  testing::LoadedSkeleton loaded;
  WalkRig rig;
  PathWalk walk;
  std::vector<Eigen::Vector3d> P;
  Eigen::Vector3d at(int frame, int joint) const {
    return P[size_t(frame) * size_t(walk.motion.joint_count) + size_t(joint)];
  }
};

Walked WalkOn(const std::string& skeleton, const PathPolyline& path, const std::vector<StepSegment>& segments,
              const GroundSurface* ground, bool clamp = false) {
  Walked w{LoadBvhSkeleton(FixtureSkeleton(skeleton)), {}, {}, {}};
  w.rig = BuildWalkRig(w.loaded.clip.skeleton, w.loaded.roles);
  PathWalkOptions options;
  options.fps = 60.0;
  options.ground = ground;
  options.clamp = clamp;
  w.walk = SynthesizePathWalk(w.rig, path, segments, nullptr, options);
  w.P = WorldPositions(w.loaded.clip.skeleton, w.walk.motion);
  return w;
}

TEST(PathWalkGround, AFlatMeshUnderThePathChangesNothing) {
  const PathPolyline path = PathPolyline::Build({{0, 0, 0}, {0, 5, 0}});
  MeshBuilder m;
  m.Quad({-3, -3, 0}, {3, -3, 0}, {3, 8, 0}, {-3, 8, 0});
  const GroundSurface flat = GroundSurface::FromMesh(m.v, m.t);
  const std::vector<StepSegment> segments = {{0, 0.7, 0.08, 0}};  // Above the margin.
  const Walked a = WalkOn("cmu_like.bvh", path, segments, nullptr);
  const Walked b = WalkOn("cmu_like.bvh", path, segments, &flat);
  ASSERT_EQ(a.walk.motion.frame_count, b.walk.motion.frame_count);
  double worst = 0.0;
  for (size_t k = 0; k < a.P.size(); ++k) worst = std::max(worst, (a.P[k] - b.P[k]).norm());
  EXPECT_LT(worst, 1e-12);
}

TEST(PathWalkGround, ClimbsAStaircaseTheSegmentsDoNotKnow) {
  const GroundSurface stairs = Staircase();
  const PathPolyline path = PathPolyline::Build({{0, 0, 0}, {0, 5.5, 0}});
  const std::vector<StepSegment> segments = {{0, 0.6, 0.04, 0}};  // Flat, rise 0, a low step height.
  for (const std::string& skeleton : FixtureSkeletonNames()) {
    SCOPED_TRACE(skeleton);
    const Walked w = WalkOn(skeleton, path, segments, &stairs);
    const PathWalk& walk = w.walk;
    const int ankle[2] = {w.loaded.roles.side[0].ankle, w.loaded.roles.side[1].ankle};
    const int toe[2] = {w.loaded.roles.side[0].toe, w.loaded.roles.side[1].toe};
    auto ground = [&](const Eigen::Vector3d& p) {
      return GroundHeightAt(path, walk.plan.segments, &stairs, p.head<2>(), p.z() + 0.5);
    };

    // Footprints on the treads: the last ones on the landing, every planted joint exactly there and
    // on the surface (the sole's highest point under it, never in it).
    EXPECT_NEAR(walk.plan.footprints.back().ground_z, 0.48, 1e-9);
    int on_steps = 0;
    for (const PathWalkFootprint& fp : walk.footprints) {
      const int s = fp.footprint.foot;
      EXPECT_EQ(fp.footprint.pitch_rad, 0.0);
      EXPECT_GE(fp.footprint.ground_z, ground(fp.footprint.position) - 1e-9);
      EXPECT_NEAR(fp.footprint.ground_z, ground(fp.toe_position), 0.12 + 1e-9);
      if (fp.footprint.ground_z > 0.06 && fp.footprint.ground_z < 0.42) ++on_steps;
      const Eigen::Vector3d planted = fp.footprint.position + Eigen::Vector3d(0, 0, walk.ankle_height_m[s]);
      for (int f = fp.ankle_planted.first; f <= fp.ankle_planted.last; ++f)
        ASSERT_LT((w.at(f, ankle[s]) - planted).norm(), 1e-6);
    }
    EXPECT_GE(on_steps, 1);
    // No planted sole across a tread's edge: heel and tip on the same level.
    for (const PathWalkFootprint& fp : walk.footprints) {
      const Footprint& f = fp.footprint;
      const SoleRectangle& sole = walk.plan.sole[f.foot];
      const Eigen::Vector3d forward(-std::sin(f.heading_rad), std::cos(f.heading_rad), 0.0);
      EXPECT_NEAR(ground(f.position - sole.heel_m * forward), ground(f.position + sole.front_m * forward), 0.005)
          << "footprint at y " << f.position.y();
    }

    // Nothing through the ground on any frame: ankle and toe over the mesh under them.
    double worst = 0.0;
    for (int f = 0; f < walk.motion.frame_count; ++f)
      for (int s = 0; s < 2; ++s) {
        const double d1 = ground(w.at(f, ankle[s])) + walk.ankle_height_m[s] - w.at(f, ankle[s]).z();
        const double d2 = ground(w.at(f, toe[s])) + walk.toe_height_m[s] - w.at(f, toe[s]).z();
        worst = std::max({worst, d1, d2});
      }
    EXPECT_LT(worst, 0.005);

    // Every swing's apex clears the highest tread edge under the swept sole by the margin, and its step
    // height is at least the segment's.
    for (const PathWalkSwing& sw : walk.swings) {
      const int s = sw.foot;
      const Footprint& a = walk.footprints[size_t(sw.from_footprint)].footprint;
      const Footprint& b = walk.footprints[size_t(sw.to_footprint)].footprint;
      double highest = std::max(a.ground_z, b.ground_z);
      for (int i = 0; i <= 50; ++i) {
        const Eigen::Vector3d p = a.position + (b.position - a.position) * (i / 50.0);
        const Eigen::Vector3d forward(-std::sin(a.heading_rad), std::cos(a.heading_rad), 0.0);
        for (double d : {-0.05, 0.0, 0.1, 0.2}) highest = std::max(highest, ground(p + forward * d));
      }
      double apex = -1e9;
      for (int f = sw.start_frame; f <= sw.end_frame; ++f) apex = std::max(apex, w.at(f, ankle[s]).z());
      EXPECT_GE(apex - walk.ankle_height_m[s] - highest, kGroundClearanceLegs * w.rig.leg_length_m - 0.005)
          << "swing " << sw.to_footprint;
      EXPECT_GE(sw.clearance_m, 0.04 - 1e-12);
    }
  }
}

// Blocks, three steps up to a landing and two down, all on a floor, none known to the one flat
// segment (the terrain sample scene's ground). Its 0.65 m steps take two treads in one swing, and a
// landing slides just past a nosing: the swing must still keep its ankle over the tread above until
// it has passed it (the end of the swing is over its footprint only where nothing higher lies there).
TEST(PathWalkGround, ASwingDownTwoTreadsKeepsItsAnkleOutOfTheTreadAbove) {
  MeshBuilder m;
  m.Quad({-1.5, -1.5, 0}, {1.5, -1.5, 0}, {1.5, 10.5, 0}, {-1.5, 10.5, 0});
  auto block = [&](double x0, double y0, double x1, double y1, double z) {
    m.Quad({x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z});
    m.Quad({x0, y0, 0}, {x1, y0, 0}, {x1, y0, z}, {x0, y0, z});
    m.Quad({x0, y1, 0}, {x1, y1, 0}, {x1, y1, z}, {x0, y1, z});
  };
  block(-0.5, 1.4, 0.4, 2.0, 0.04);
  block(-0.3, 2.0, 0.6, 2.5, 0.08);
  block(-0.6, 2.5, 0.2, 3.3, 0.03);
  block(-0.4, 3.3, 0.5, 3.8, 0.06);
  double y = 5.2;
  for (double z : {0.12, 0.24, 0.36}) block(-0.6, y, 0.6, y + 0.32, z), y += 0.32;
  block(-0.6, y, 0.6, y + 1.0, 0.36), y += 1.0;
  for (double z : {0.24, 0.12}) block(-0.6, y, 0.6, y + 0.32, z), y += 0.32;
  const GroundSurface terrain = GroundSurface::FromMesh(m.v, m.t, "terrain");
  const PathPolyline path = PathPolyline::Build({{0, 0, 0}, {0, 9, 0}});
  for (const std::string& skeleton : FixtureSkeletonNames()) {
    SCOPED_TRACE(skeleton);
    const Walked w = WalkOn(skeleton, path, {{0, 0.65, 0.12, 0}}, &terrain);
    const int joints[2][2] = {{w.loaded.roles.side[0].ankle, w.loaded.roles.side[1].ankle},
                              {w.loaded.roles.side[0].toe, w.loaded.roles.side[1].toe}};
    const double heights[2][2] = {{w.walk.ankle_height_m[0], w.walk.ankle_height_m[1]},
                                  {w.walk.toe_height_m[0], w.walk.toe_height_m[1]}};
    double worst = -1.0;
    int worst_frame = -1;
    for (int f = 0; f < w.walk.motion.frame_count; ++f)
      for (int j = 0; j < 2; ++j)
        for (int s = 0; s < 2; ++s) {
          const Eigen::Vector3d p = w.at(f, joints[j][s]);
          const double depth =
              GroundHeightAt(path, w.walk.plan.segments, &terrain, p.head<2>(), p.z() + 0.5) + heights[j][s] - p.z();
          if (depth > worst) worst = depth, worst_frame = f;
        }
    EXPECT_LT(worst, 1e-6) << "a joint " << worst * 1000.0 << " mm through the ground at frame " << worst_frame;
    // Stance feet stay exactly on their footprints.
    for (const PathWalkFootprint& fp : w.walk.footprints) {
      const int s = fp.footprint.foot;
      const Eigen::Vector3d planted = fp.footprint.position + Eigen::Vector3d(0, 0, w.walk.ankle_height_m[s]);
      for (int f = fp.ankle_planted.first; f <= fp.ankle_planted.last; ++f)
        ASSERT_LT((w.at(f, joints[0][s]) - planted).norm(), 1e-6);
    }
  }
}

TEST(PathWalkGround, ACeilingOverTheStairsIsOverheadNotGround) {
  MeshBuilder m;
  m.Quad({-2, -2, 0}, {2, -2, 0}, {2, 7, 0}, {-2, 7, 0});
  for (int i = 0; i < 4; ++i) m.Box(-1, 1, 2.0 + 0.35 * i, 7.0, 0.12 * (i + 1));
  m.Quad({-3, -3, 2.3}, {3, -3, 2.3}, {3, 8, 2.3}, {-3, 8, 2.3});  // A room's ceiling.
  m.Box(-0.3, 0.3, 1.0, 1.1, 1.2);  // A lintel over the path: a cast from above sees its top, 1.2 m up.
  const GroundSurface room = GroundSurface::FromMesh(m.v, m.t);
  const GroundSurface stairs = Staircase();
  const PathPolyline path = PathPolyline::Build({{0, 0, 0}, {0, 5.5, 0}});
  const Walked a = WalkOn("cmu_like.bvh", path, {{0, 0.6, 0.04, 0}}, &stairs);
  const Walked b = WalkOn("cmu_like.bvh", path, {{0, 0.6, 0.04, 0}}, &room);
  ASSERT_EQ(a.P.size(), b.P.size());
  double worst = 0.0;
  for (size_t k = 0; k < a.P.size(); ++k) worst = std::max(worst, (a.P[k] - b.P[k]).norm());
  EXPECT_EQ(worst, 0.0);
}

TEST(PathWalkGround, APlannedSoleOverAnEdgeSlidesOffItAndTooHighAClimbIsRefused) {
  // A 10 cm step from y = 0.8, then a 40 cm one from y = 2.0. Footprints every 0.5 m; the sole runs
  // from 5 cm behind the ankle to 15 cm ahead, so the one at y = 0.7 straddles the first edge.
  MeshBuilder m;
  m.Quad({-2, -2, 0}, {2, -2, 0}, {2, 5, 0}, {-2, 5, 0});
  m.Box(-1, 1, 0.8, 5.0, 0.1);
  const GroundSurface low = GroundSurface::FromMesh(m.v, m.t);
  m.Box(-1, 1, 2.0, 5.0, 0.5);
  const GroundSurface high = GroundSurface::FromMesh(m.v, m.t);
  const PathPolyline path = PathPolyline::Build({{0, 0, 0}, {0, 3, 0}});
  FootstepRequest r;
  r.segments = {{0, 0.5, 0.08, 0.3}};  // The rise is not used on a ground.
  r.leg_length_m = 0.85;
  r.step_width_m = 0.2;
  r.sole_center_offset_m = 0.05;
  r.sole[0] = r.sole[1] = SoleRectangle{0.05, 0.15, 0.03};
  r.ground = &low;
  r.start = r.end = WalkEnd::kMidStride;  // Footprints every 0.5 m from the start, none at the ends.
  const FootstepPlan plan = PlanFootsteps(path, r);
  EXPECT_TRUE(plan.warnings.empty()) << plan.warnings.front();
  // The footprint at y = 0.7 (sole 0.65-0.85) slides back along its heading until its sole is off the
  // edge and its toes have the room to climb the 10 cm the swing needs (at kSwingClimbSlope, within
  // the 5 mm a level allows and the spacing of the samples ahead); no sole straddles it and every one
  // stands on its level.
  int straddling = 0, slid = 0;
  for (const Footprint& f : plan.footprints) {
    const double heel = f.position.y() - 0.05, tip = f.position.y() + 0.15;
    EXPECT_EQ(f.ground_z, heel >= 0.8 - 1e-9 ? 0.1 : 0.0) << "footprint at y " << f.position.y();
    if (heel < 0.8 - 1e-9 && tip > 0.8 + 1e-9) ++straddling;
    if (f.slid_m != 0.0) {
      ++slid;
      EXPECT_LT(f.slid_m, 0.0);
      EXPECT_NEAR(0.8 - tip, (0.1 - 0.005) / kSwingClimbSlope, 0.012) << "slid by " << f.slid_m;
    }
  }
  EXPECT_EQ(straddling, 0);
  EXPECT_EQ(slid, 1);
  r.ground = &high;
  try {
    PlanFootsteps(path, r);
    ADD_FAILURE() << "a 40 cm climb in one step was planned";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("segments: ground: footprint"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("more than a step can climb (0.255 m"), std::string::npos) << e.what();
  }
  r.clamp = true;
  EXPECT_FALSE(PlanFootsteps(path, r).warnings.empty());

  // Past the mesh's end the path's own height is the ground, and the planner says so.
  r.clamp = false;
  r.ground = &low;
  const FootstepPlan beyond = PlanFootsteps(PathPolyline::Build({{0, 0, 0}, {0, 6, 0}}), r);
  EXPECT_EQ(beyond.footprints.back().ground_z, 0.0);
  ASSERT_FALSE(beyond.warnings.empty());
  EXPECT_NE(beyond.warnings.back().find("has no ground under it"), std::string::npos) << beyond.warnings.back();
}

TEST(PathWalkGround, PitchesThePlantedFootToASlopeAndRefusesASteepOne) {
  const PathPolyline path = PathPolyline::Build({{0, 0, 0}, {0, 5, 0}});
  auto ramp = [](double slope) {
    // Flat to y = 1, then rising at `slope` along +Y.
    std::vector<std::vector<double>> h(41, std::vector<double>(9));
    for (int i = 0; i < 41; ++i)
      for (int j = 0; j < 9; ++j) h[size_t(i)][size_t(j)] = std::max(0.0, (-2.0 + 0.25 * i) - 1.0) * slope;
    return GroundSurface::FromHeightField({-1.0, -2.0}, 0.25, h, "ramp");
  };
  const GroundSurface gentle = ramp(0.15);
  const Walked w = WalkOn("cmu_like.bvh", path, {{0, 0.6, 0.08, 0}}, &gentle);
  const int ankle[2] = {w.loaded.roles.side[0].ankle, w.loaded.roles.side[1].ankle};
  int pitched = 0;
  for (const PathWalkFootprint& fp : w.walk.footprints) {
    const int s = fp.footprint.foot;
    if (fp.footprint.position.y() > 1.5) {
      EXPECT_NEAR(fp.footprint.pitch_rad, std::atan(0.15), 1e-9);
      EXPECT_NEAR(fp.footprint.ground_z, 0.15 * (fp.footprint.position.y() - 1.0), 1e-9);
      ++pitched;
    }
    const Eigen::Vector3d planted =
        fp.footprint.position + Eigen::Vector3d(0, 0, w.walk.ankle_height_m[s] / std::cos(fp.footprint.pitch_rad));
    for (int f = fp.ankle_planted.first; f <= fp.ankle_planted.last; ++f)
      ASSERT_LT((w.at(f, ankle[s]) - planted).norm(), 1e-6);
  }
  EXPECT_GE(pitched, 3);

  const GroundSurface steep = ramp(0.5);  // 26.6 degrees.
  try {
    WalkOn("cmu_like.bvh", path, {{0, 0.6, 0.08, 0}}, &steep);
    ADD_FAILURE() << "a 27-degree slope was walked";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("steeper than the 20.0 degrees"), std::string::npos) << e.what();
  }
  const Walked clamped = WalkOn("cmu_like.bvh", path, {{0, 0.6, 0.08, 0}}, &steep, true);
  bool warned = false;
  for (const std::string& m : clamped.walk.warnings) warned |= m.find("pitched to 20 degrees") != std::string::npos;
  EXPECT_TRUE(warned);
}

}  // namespace
}  // namespace walktune
