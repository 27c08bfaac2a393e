#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>

#include "walktune/error.h"
#include "walktune/path/footstep_planner.h"
#include "walktune/path/path_polyline.h"

namespace walktune {
namespace {

constexpr double kLeg = 0.9;

PathPolyline Straight(double length) { return PathPolyline::Build({{0, 0, 0}, {0, length, 0}}); }

// The layout tests below describe mid-stride ends (footprints half a step in from every segment end);
// standing ends have their own test.
FootstepRequest Request(std::vector<StepSegment> segments, bool clamp = false, WalkEnd ends = WalkEnd::kMidStride) {
  FootstepRequest r;
  r.segments = std::move(segments);
  r.start = r.end = ends;
  r.leg_length_m = kLeg;
  r.step_width_m = 0.14;
  r.clamp = clamp;
  r.source = "SEG.json";
  return r;
}

std::string ErrorOf(const PathPolyline& path, const FootstepRequest& r) {
  try {
    PlanFootsteps(path, r);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(PathPolyline, ArcLengthHeadingAndProjection) {
  const PathPolyline p = PathPolyline::Build({{0, 0, 0}, {0, 2, 0}, {0, 2, 0}, {-2, 2, 1}});
  EXPECT_EQ(p.points().size(), 3u);  // The repeated point is merged.
  EXPECT_NEAR(p.length(), 4.0, 1e-12);
  EXPECT_NEAR(p.At(1.0).heading_rad, 0.0, 1e-12);
  EXPECT_NEAR(p.At(3.0).heading_rad, M_PI / 2, 1e-12);  // Along -X.
  EXPECT_NEAR(p.At(3.0).position.z(), 0.5, 1e-12);
  EXPECT_NEAR(p.At(-1.0).position.y(), -1.0, 1e-12);    // Extended before the start.
  EXPECT_NEAR(p.Project({0.3, 1.5}), 1.5, 1e-12);
  EXPECT_NEAR(p.Project({-1.0, 2.4}), 3.0, 1e-12);
  EXPECT_THROW(PathPolyline::Build({{0, 0, 0}}), Error);
  EXPECT_THROW(PathPolyline::Build({{0, 0, 0}, {0, 0, 5}}), Error);  // No length in the ground plane.
  EXPECT_THROW(PathPolyline::Build({{0, 0, 0}, {0, NAN, 0}}), Error);
}

TEST(FootstepPlanner, WholeStepsPerSegmentAlternatingFeet) {
  const PathPolyline path = Straight(5.0);
  const FootstepPlan plan = PlanFootsteps(path, Request({{0.0, 0.7, 0.1, 0.0}, {3.0, 0.45, 0.25, 0.0}}));
  ASSERT_EQ(plan.segments.size(), 2u);
  EXPECT_EQ(plan.segments[0].step_count, 4);  // 3 m / 0.7 -> 4.29 -> 4 steps of 0.75 m.
  EXPECT_NEAR(plan.segments[0].step_length_m, 0.75, 1e-12);
  EXPECT_NEAR(plan.segments[0].stretch, 0.75 / 0.7, 1e-12);
  EXPECT_EQ(plan.segments[1].step_count, 4);  // 2 m / 0.45 -> 4.44 -> 4 steps of 0.5 m.
  ASSERT_EQ(plan.footprints.size(), 1u + 8u);
  EXPECT_EQ(plan.footprints[0].foot, 1);      // The trailing right foot before the start.
  EXPECT_NEAR(plan.footprints[0].arc_m, -0.375, 1e-12);
  for (size_t k = 1; k < plan.footprints.size(); ++k) {
    const Footprint& f = plan.footprints[k];
    EXPECT_EQ(f.foot, int(k + 1) % 2) << k;  // 1: left, 2: right, ...
    EXPECT_GT(f.arc_m, plan.footprints[k - 1].arc_m);
    // Left is -X when walking along +Y, half the step width to each side.
    EXPECT_NEAR(f.position.x(), f.foot == 0 ? -0.07 : 0.07, 1e-12);
    EXPECT_NEAR(f.position.y(), f.arc_m, 1e-12);
  }
  // Footprints sit inside their segment, half a step from its ends.
  EXPECT_NEAR(plan.footprints[1].arc_m, 0.375, 1e-12);
  EXPECT_NEAR(plan.footprints[4].arc_m, 2.625, 1e-12);
  EXPECT_NEAR(plan.footprints[5].arc_m, 3.25, 1e-12);
  EXPECT_EQ(plan.footprints[5].segment, 1);
  // The swing landing on the first footprint of the high segment uses the higher step height.
  EXPECT_NEAR(plan.landing_step_height_m[4], 0.1, 1e-12);
  EXPECT_NEAR(plan.landing_step_height_m[5], 0.25, 1e-12);
}

TEST(FootstepPlanner, RiseRaisesTheGroundOfItsSegment) {
  const PathPolyline path = Straight(3.0);
  const FootstepPlan plan =
      PlanFootsteps(path, Request({{0.0, 0.6, 0.08, 0.0}, {1.2, 0.3, 0.08, 0.15}, {1.5, 0.3, 0.08, 0.3}, {1.8, 0.6, 0.08, 0.3}}));
  for (const Footprint& f : plan.footprints) {
    EXPECT_NEAR(f.ground_z, plan.segments[size_t(f.segment)].rise_m, 1e-12);
    EXPECT_NEAR(f.position.z(), f.ground_z, 1e-12);
  }
  EXPECT_NEAR(GroundHeight(path, plan.segments, 1.3), 0.15, 1e-12);
  EXPECT_NEAR(GroundHeight(path, plan.segments, -0.5), 0.0, 1e-12);
  EXPECT_NEAR(GroundHeight(path, plan.segments, 9.0), 0.3, 1e-12);
}

TEST(FootstepPlanner, CurvesTurnTheFeetAndSeparateInnerFromOuter) {
  // A half circle of radius 3 turning left (counter-clockwise seen from above).
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i <= 180; ++i) {
    const double a = M_PI * i / 180.0;
    pts.emplace_back(3.0 * std::cos(a) - 3.0, 3.0 * std::sin(a), 0.0);
  }
  const PathPolyline path = PathPolyline::Build(pts);
  const FootstepPlan plan = PlanFootsteps(path, Request({{0.0, 0.7, 0.1, 0.0}}));
  double inner = 0.0, outer = 0.0;
  int inner_n = 0, outer_n = 0;
  for (size_t k = 1; k + 2 < plan.footprints.size(); ++k) {
    const Footprint& a = plan.footprints[k];
    const Footprint& b = plan.footprints[k + 2];  // Same foot, one stride later.
    const double expected = a.arc_m / 3.0;       // Tangent heading of the circle at that arc.
    EXPECT_NEAR(AngleDifference(a.heading_rad, expected), 0.0, 1e-3) << k;
    (a.foot == 0 ? inner : outer) += (b.position - a.position).head<2>().norm();
    ++(a.foot == 0 ? inner_n : outer_n);
  }
  // Turning left, the left foot is the inner one and covers less ground per stride.
  ASSERT_GT(inner_n, 0);
  ASSERT_GT(outer_n, 0);
  EXPECT_LT(inner / inner_n, outer / outer_n);
}

TEST(FootstepPlanner, InvalidAndInfeasibleRequestsNameTheSegment) {
  const PathPolyline path = Straight(4.0);
  EXPECT_NE(ErrorOf(path, Request({})).find("no segments"), std::string::npos);
  EXPECT_NE(ErrorOf(path, Request({{0.5, 0.7, 0.1, 0}})).find("SEG.json: segments[0].start_m"), std::string::npos);
  EXPECT_NE(ErrorOf(path, Request({{0, 0.7, 0.1, 0}, {2, 0.7, 0.1, 0}, {1.5, 0.7, 0.1, 0}}))
                .find("segments[2].start_m"),
            std::string::npos);
  EXPECT_NE(ErrorOf(path, Request({{0, 0.7, 0.1, 0}, {5, 0.7, 0.1, 0}})).find("not before the end"), std::string::npos);
  const std::string too_long = ErrorOf(path, Request({{0, 0.7, 0.1, 0}, {2, 1.5, 0.1, 0}}));
  EXPECT_NE(too_long.find("segments[1].step_length_m"), std::string::npos) << too_long;
  EXPECT_NE(too_long.find("above what the walk allows"), std::string::npos);
  EXPECT_NE(ErrorOf(path, Request({{0, 0.7, 0.1, 0}, {2, 0.7, 0.1, 0.4}})).find("segments[1].rise_m"), std::string::npos);
  EXPECT_NE(ErrorOf(path, Request({{0, 0.7, 0.6, 0}})).find("segments[0].step_height_m"), std::string::npos);
  EXPECT_NE(ErrorOf(path, Request({{0, 0.7, 0.1, 0}, {3.9, 0.7, 0.1, 0}})).find("shorter than the shortest step"),
            std::string::npos);
  EXPECT_NE(ErrorOf(path, Request({{0, NAN, 0.1, 0}})).find("not a finite number"), std::string::npos);
}

TEST(FootstepPlanner, ClampingWarnsAndStaysWithinTheLimits) {
  const PathPolyline path = Straight(4.0);
  const FootstepPlan plan = PlanFootsteps(path, Request({{0, 0.7, 0.1, 0}, {2, 1.5, 0.1, 0.5}}, true));
  EXPECT_LE(plan.segments[1].step_length_m, 1.2 * kLeg + 1e-12);
  EXPECT_NEAR(plan.segments[1].rise_m, 0.3 * kLeg, 1e-12);
  EXPECT_TRUE(plan.segments[1].clamped);
  ASSERT_GE(plan.warnings.size(), 2u);
  EXPECT_NE(plan.warnings[0].find("clamped"), std::string::npos);
}

TEST(FootstepPlanner, StandingEndsPutTheFeetSideBySideWithShorterStepsNextToThem) {
  const PathPolyline path = Straight(4.7625);
  const FootstepPlan plan =
      PlanFootsteps(path, Request({{0.0, 0.7, 0.1, 0.0}, {2.625, 0.45, 0.25, 0.0}}, false, WalkEnd::kStanding));
  ASSERT_EQ(plan.segments.size(), 2u);
  EXPECT_EQ(plan.start, WalkEnd::kStanding);
  // 2.625 m = the standing footprint, steps of 0.5, 0.75, 1, 1 steps, then half a step to the boundary:
  // 3.75 steps of exactly the asked-for 0.7 m.
  EXPECT_EQ(plan.segments[0].step_count, 5);
  EXPECT_NEAR(plan.segments[0].step_length_m, 0.7, 1e-12);
  // 2.1375 m = half a step in, 1, 1, 1, 0.75 and 0.5 steps into the stop: 4.75 steps of 0.45 m.
  EXPECT_EQ(plan.segments[1].step_count, 6);
  EXPECT_NEAR(plan.segments[1].step_length_m, 0.45, 1e-12);
  const std::vector<Footprint>& F = plan.footprints;
  ASSERT_EQ(F.size(), 1u + 5u + 6u + 1u);  // The standing pair and the closing foot count once.
  // Side by side at the start and at the end: same arc and heading, one step width apart.
  for (size_t a : {size_t(0), F.size() - 2}) {
    EXPECT_NEAR(F[a].arc_m, F[a + 1].arc_m, 1e-12) << a;
    EXPECT_NEAR(F[a].heading_rad, F[a + 1].heading_rad, 1e-12) << a;
    EXPECT_NEAR((F[a].position - F[a + 1].position).norm(), 0.14, 1e-12) << a;
  }
  EXPECT_NEAR(F[0].arc_m, 0.0, 1e-12);
  EXPECT_EQ(F[0].foot, 1);
  EXPECT_NEAR(F.back().arc_m, 4.7625, 1e-12);
  // Steps grow 0.5, 0.75, 1 steps from the start and shrink 0.75, 0.5 into the stop.
  EXPECT_NEAR(F[2].arc_m - F[1].arc_m, 0.35, 1e-12);
  EXPECT_NEAR(F[3].arc_m - F[2].arc_m, 0.525, 1e-12);
  EXPECT_NEAR(F[4].arc_m - F[3].arc_m, 0.7, 1e-12);
  EXPECT_NEAR(F[5].arc_m, 2.625 - 0.35, 1e-12);  // Half a step before the segment boundary, as mid-stride.
  EXPECT_NEAR(F[6].arc_m, 2.625 + 0.225, 1e-12);
  EXPECT_NEAR(F[F.size() - 4].arc_m - F[F.size() - 5].arc_m, 0.45, 1e-12);
  EXPECT_NEAR(F[F.size() - 3].arc_m - F[F.size() - 4].arc_m, 0.3375, 1e-12);
  EXPECT_NEAR(F[F.size() - 2].arc_m - F[F.size() - 3].arc_m, 0.225, 1e-12);
  for (size_t k = 1; k < F.size(); ++k) EXPECT_NE(F[k].foot, F[k - 1].foot) << k;

  // The inner segments are laid out as mid-stride.
  const FootstepPlan mid = PlanFootsteps(
      path, Request({{0.0, 0.7, 0.1, 0.0}, {2.0, 0.6, 0.1, 0.0}, {3.5, 0.45, 0.25, 0.0}}, false, WalkEnd::kMidStride));
  const FootstepPlan standing = PlanFootsteps(
      path, Request({{0.0, 0.7, 0.1, 0.0}, {2.0, 0.6, 0.1, 0.0}, {3.5, 0.45, 0.25, 0.0}}, false, WalkEnd::kStanding));
  std::vector<double> mid_arcs, standing_arcs;
  for (const Footprint& f : mid.footprints)
    if (f.segment == 1) mid_arcs.push_back(f.arc_m);
  for (const Footprint& f : standing.footprints)
    if (f.segment == 1) standing_arcs.push_back(f.arc_m);
  EXPECT_EQ(mid_arcs, standing_arcs);

  // A path too short for the ramps still starts and stops standing.
  const FootstepPlan one = PlanFootsteps(Straight(0.6), Request({{0.0, 0.7, 0.1, 0.0}}, false, WalkEnd::kStanding));
  // One step of 1.2 m would be beyond the limits; two, half a step each: 0.3 m, then 0.3 m to the end.
  ASSERT_EQ(one.footprints.size(), 5u);
  EXPECT_NEAR(one.footprints[2].arc_m, 0.3, 1e-12);
  EXPECT_NEAR(one.footprints[3].arc_m, 0.6, 1e-12);
  EXPECT_NEAR(one.footprints[4].arc_m, 0.6, 1e-12);
}

}  // namespace
}  // namespace walktune

// Turning: corners rounded so that no step turns the feet by more than the limit, turning steps where
// the path leaves no room, soles that neither overlap nor cross.
namespace walktune {
namespace {

constexpr double kDeg = M_PI / 180.0;

FootstepRequest TurningRequest(double step_length = 0.7) {
  FootstepRequest r = Request({{0.0, step_length, 0.1, 0.0}});
  r.sole[0] = r.sole[1] = SoleRectangle{0.05, 0.2, 0.045};
  r.sole_center_offset_m = 0.05;
  return r;
}

std::array<Eigen::Vector2d, 4> Corners(const Footprint& f, const SoleRectangle& s) {
  const Eigen::Vector2d p = f.position.head<2>(), fwd = DirectionOf(f.heading_rad), left = LeftOf(f.heading_rad);
  return {p - s.heel_m * fwd + s.half_width_m * left, p + s.front_m * fwd + s.half_width_m * left,
          p + s.front_m * fwd - s.half_width_m * left, p - s.heel_m * fwd - s.half_width_m * left};
}

// Projections of two rectangles on every edge normal overlap: the rectangles do.
bool Overlap(const std::array<Eigen::Vector2d, 4>& a, const std::array<Eigen::Vector2d, 4>& b) {
  for (const auto* r : {&a, &b})
    for (int e = 0; e < 2; ++e) {
      const Eigen::Vector2d d = (*r)[size_t(e + 1)] - (*r)[size_t(e)], axis(-d.y(), d.x());
      double alo = 1e9, ahi = -1e9, blo = 1e9, bhi = -1e9;
      for (const auto& p : a) alo = std::min(alo, axis.dot(p)), ahi = std::max(ahi, axis.dot(p));
      for (const auto& p : b) blo = std::min(blo, axis.dot(p)), bhi = std::max(bhi, axis.dot(p));
      if (ahi <= blo || bhi <= alo) return false;
    }
  return true;
}

struct TurnFigures {
  double max_turn_deg = 0.0;
  bool overlap = false, crossing = false;
};

TurnFigures Measure(const FootstepPlan& plan, const FootstepRequest& r) {
  TurnFigures out;
  const std::vector<Footprint>& F = plan.footprints;
  for (size_t k = 1; k < F.size(); ++k) {
    const Footprint &a = F[k - 1], &b = F[k];
    const double turn = AngleDifference(b.heading_rad, a.heading_rad);
    out.max_turn_deg = std::max(out.max_turn_deg, std::abs(turn) / kDeg);
    out.overlap = out.overlap || Overlap(Corners(a, r.sole[a.foot]), Corners(b, r.sole[b.foot]));
    const Footprint& left = a.foot == 0 ? a : b;
    const Footprint& right = a.foot == 0 ? b : a;
    // The inner foot of a turn stays on its side of the outer footprint's line.
    if (turn >= 0.0)
      for (const auto& p : Corners(left, r.sole[0]))
        out.crossing = out.crossing || (p - right.position.head<2>()).dot(LeftOf(right.heading_rad)) <= 0.0;
    if (turn <= 0.0)
      for (const auto& p : Corners(right, r.sole[1]))
        out.crossing = out.crossing || (p - left.position.head<2>()).dot(LeftOf(left.heading_rad)) >= 0.0;
  }
  return out;
}

TEST(Turning, ARightAngleCornerIsRoundedWithinTheLimit) {
  const PathPolyline path = PathPolyline::Build({{0, 0, 0}, {0, 3, 0}, {-3, 3, 0}});  // 3 m, then left.
  const FootstepRequest r = TurningRequest();
  const FootstepPlan plan = PlanFootsteps(path, r);
  ASSERT_EQ(plan.trajectory.corners().size(), 1u);
  const BodyTrajectory::Corner& c = plan.trajectory.corners()[0];
  // A 0.7 m step turning 40 degrees: a 1.003 m radius, room for it on both 3 m legs.
  EXPECT_NEAR(c.radius_m, 0.7 / (40.0 * kDeg), 1e-9);
  EXPECT_FALSE(c.tight());
  EXPECT_EQ(plan.turning_steps, 0);
  const TurnFigures m = Measure(plan, r);
  EXPECT_LE(m.max_turn_deg, 40.0 + 1e-9);
  EXPECT_GT(m.max_turn_deg, 25.0);  // It does turn: the corner is not smeared over the whole path.
  EXPECT_FALSE(m.overlap);
  EXPECT_FALSE(m.crossing);
  EXPECT_NEAR(AngleDifference(plan.footprints.back().heading_rad, M_PI / 2), 0.0, 1e-9);
  // Before the rounding begins the footprints are those of the straight leg.
  for (const Footprint& f : plan.footprints)
    if (f.position.y() < 3.0 - c.tangent_m - 0.3) {
      EXPECT_NEAR(f.heading_rad, 0.0, 1e-12);
      EXPECT_NEAR(f.position.x(), f.foot == 0 ? -0.07 : 0.07, 1e-12);
    }
  // A smaller limit rounds wider and takes more steps through the corner.
  FootstepRequest tight = r;
  tight.limits.max_turn_per_step_deg = 25.0;
  const FootstepPlan wide = PlanFootsteps(path, tight);
  EXPECT_LE(Measure(wide, tight).max_turn_deg, 25.0 + 1e-9);
  EXPECT_GT(wide.trajectory.corners()[0].radius_m, c.radius_m);
}

TEST(Turning, ANarrowUTurnGetsTurningSteps) {
  // Turning right twice, 0.6 m apart.
  const PathPolyline path = PathPolyline::Build({{0, 0, 0}, {0, 3, 0}, {0.6, 3, 0}, {0.6, 0, 0}});
  const FootstepRequest r = TurningRequest();
  const FootstepPlan plan = PlanFootsteps(path, r);
  ASSERT_EQ(plan.trajectory.corners().size(), 2u);
  for (const BodyTrajectory::Corner& c : plan.trajectory.corners()) {
    EXPECT_NEAR(c.radius_m, 0.3, 1e-9);  // Half the width: the two corners make one half circle.
    EXPECT_TRUE(c.tight());
  }
  EXPECT_GT(plan.turning_steps, 0);
  const TurnFigures m = Measure(plan, r);
  EXPECT_LE(m.max_turn_deg, 40.0 + 1e-9);
  EXPECT_FALSE(m.overlap);
  EXPECT_FALSE(m.crossing);
  EXPECT_NEAR(AngleDifference(plan.footprints.back().heading_rad, M_PI), 0.0, 1e-9);
  int turning = 0;
  for (const SegmentPlan& s : plan.segments) turning += s.turning_steps;
  EXPECT_EQ(turning, plan.turning_steps);
  // Turning steps are short: the body covers less ground than its walking distance through them.
  EXPECT_LT(plan.trajectory.Covered(plan.trajectory.length()), plan.trajectory.length() - 0.1);
}

TEST(Turning, APathThatDoublesBackTurnsOnTheSpot) {
  const PathPolyline path = PathPolyline::Build({{0, 0, 0}, {0, 3, 0}, {0, 0.5, 0}});
  const FootstepRequest r = TurningRequest();
  const FootstepPlan plan = PlanFootsteps(path, r);
  ASSERT_EQ(plan.trajectory.corners().size(), 1u);
  EXPECT_EQ(plan.trajectory.corners()[0].radius_m, 0.0);
  // 180 degrees at 40 a step: at least five footprints turn on the spot, beside the vertex.
  int near_vertex = 0;
  for (const Footprint& f : plan.footprints)
    if (f.turning) {
      EXPECT_LT((f.position.head<2>() - Eigen::Vector2d(0, 3)).norm(), 0.2);
      ++near_vertex;
    }
  EXPECT_GE(near_vertex, 4);
  EXPECT_EQ(near_vertex, plan.turning_steps);
  const TurnFigures m = Measure(plan, r);
  EXPECT_LE(m.max_turn_deg, 40.0 + 1e-9);
  EXPECT_FALSE(m.overlap);
  EXPECT_FALSE(m.crossing);
  EXPECT_NEAR(std::abs(AngleDifference(plan.footprints.back().heading_rad, 0.0)), M_PI, 1e-9);
}

TEST(Turning, AnSCurveStaysWithinTheLimitBothWays) {
  const PathPolyline path = PathPolyline::Build({{0, 0, 0}, {0, 2, 0}, {-2, 2, 0}, {-2, 4, 0}, {0, 4, 0}});
  const FootstepRequest r = TurningRequest(0.8);
  const FootstepPlan plan = PlanFootsteps(path, r);
  ASSERT_EQ(plan.trajectory.corners().size(), 3u);
  const TurnFigures m = Measure(plan, r);
  EXPECT_LE(m.max_turn_deg, 40.0 + 1e-9);
  EXPECT_FALSE(m.overlap);
  EXPECT_FALSE(m.crossing);
}

TEST(Turning, AStraightPathIsItsOwnTrajectory) {
  const PathPolyline path = PathPolyline::Build({{0, 0, 0}, {1, 2, 0.1}, {2, 4, 0.2}, {3, 6, 0.1}});
  const BodyTrajectory t = BodyTrajectory::Round(path, [](double) { return 0.7; }, 40.0 * kDeg, 0.07);
  EXPECT_TRUE(t.corners().empty());
  EXPECT_EQ(t.length(), path.length());
  for (double s = -0.5; s < path.length() + 0.5; s += 0.37) {
    EXPECT_EQ(t.At(s).position, path.At(s).position) << s;
    EXPECT_EQ(t.DistanceOfPathArc(s), s);
    EXPECT_EQ(t.Covered(s), s);
    EXPECT_EQ(t.Heading(s, 0.27), path.At(s).heading_rad);
  }
}

TEST(Turning, TheLimitIsValidated) {
  const PathPolyline path = Straight(3.0);
  FootstepRequest r = TurningRequest();
  r.limits.max_turn_per_step_deg = 5.0;
  EXPECT_NE(ErrorOf(path, r).find("max_turn_per_step_deg) must be between 10 and 90 degrees (got 5)"),
            std::string::npos)
      << ErrorOf(path, r);
  r.limits.max_turn_per_step_deg = NAN;
  EXPECT_NE(ErrorOf(path, r).find("must be between"), std::string::npos);
}

}  // namespace
}  // namespace walktune
