#include "walktune/path/footstep_planner.h"

#include <algorithm>
#include <array>
#include <limits>
#include <cmath>
#include <sstream>

#include "walktune/error.h"

namespace walktune {
namespace {

std::string Where(const FootstepRequest& r, size_t k, const char* field) {
  return r.source + ": segments[" + std::to_string(k) + "]" + (field[0] ? std::string(".") + field : "");
}

std::string Metres(double v) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << v << " m";
  return s.str();
}

void CheckFinite(const FootstepRequest& r, size_t k, const char* field, double v) {
  if (!std::isfinite(v)) throw Error(Where(r, k, field) + " is not a finite number");
}

// Clamps `value` into [lo, hi]; outside it is an error unless the request allows clamping.
double Limit(const FootstepRequest& r, size_t k, const char* field, double value, double lo, double hi,
             const std::string& why, FootstepPlan* plan, bool* clamped) {
  if (value >= lo - 1e-12 && value <= hi + 1e-12) return std::clamp(value, lo, hi);
  const double limit = value < lo ? lo : hi;
  const std::string msg = Where(r, k, field) + " = " + Metres(value) + " is " +
                          (value < lo ? "below" : "above") + " what the walk allows (" + Metres(limit) +
                          ", " + why + ")";
  if (!r.clamp) throw Error(msg + "; change the segment or allow clamping");
  plan->warnings.push_back(msg + "; clamped to " + Metres(limit));
  *clamped = true;
  return limit;
}


// Step length next to a standing end, as a fraction of the segment's step: the first step from
// standing (or the last before the feet close) is half a step, the next three quarters, then full
// steps; so the swings grow 0.5, 1.25, 1.75, 2 steps (and shrink back the same way).
double RampFactor(int steps_from_end) { return steps_from_end == 1 ? 0.5 : steps_from_end == 2 ? 0.75 : 1.0; }

// Footprints of a segment next to a standing end: p_0 at the start (ramp_in) or half a step in, then
// `inner` steps, the last footprint at the end (ramp_out) or half a step before it.
struct RampLayout {
  bool ramp_in = false, ramp_out = false;
  double Factor(int k, int inner) const {
    double f = 1.0;
    if (ramp_in) f = std::min(f, RampFactor(k));
    if (ramp_out) f = std::min(f, RampFactor(inner + 1 - k));
    return f;
  }
  // Length of the segment in full steps.
  double Units(int inner) const {
    double u = (ramp_in ? 0.0 : 0.5) + (ramp_out ? 0.0 : 0.5);
    for (int k = 1; k <= inner; ++k) u += Factor(k, inner);
    return u;
  }
};

// Corners of a footprint's sole in the ground plane.
std::array<Eigen::Vector2d, 4> SoleCorners(const Footprint& f, const SoleRectangle& sole) {
  const Eigen::Vector2d p = f.position.head<2>(), fwd = DirectionOf(f.heading_rad), left = LeftOf(f.heading_rad);
  return {p - sole.heel_m * fwd + sole.half_width_m * left, p + sole.front_m * fwd + sole.half_width_m * left,
          p + sole.front_m * fwd - sole.half_width_m * left, p - sole.heel_m * fwd - sole.half_width_m * left};
}

// Separating axes of two rectangles: overlapping when no edge direction of either separates them.
bool SolesOverlap(const std::array<Eigen::Vector2d, 4>& a, const std::array<Eigen::Vector2d, 4>& b) {
  for (const auto* rect : {&a, &b})
    for (int e = 0; e < 2; ++e) {
      const Eigen::Vector2d edge = (*rect)[size_t(e + 1)] - (*rect)[size_t(e)];
      const Eigen::Vector2d axis(-edge.y(), edge.x());
      double a_lo = 1e300, a_hi = -1e300, b_lo = 1e300, b_hi = -1e300;
      for (const Eigen::Vector2d& p : a) a_lo = std::min(a_lo, axis.dot(p)), a_hi = std::max(a_hi, axis.dot(p));
      for (const Eigen::Vector2d& p : b) b_lo = std::min(b_lo, axis.dot(p)), b_hi = std::max(b_hi, axis.dot(p));
      if (a_hi <= b_lo || b_hi <= a_lo) return false;
    }
  return true;
}

// The inner foot of a turn (the left one turning left) reaching past the outer footprint's line:
// the line through its ankle along its heading. Walking straight, neither may.
bool SolesCross(const Footprint& a, const Footprint& b, const SoleRectangle sole[2]) {
  const Footprint& left = a.foot == 0 ? a : b;
  const Footprint& right = a.foot == 0 ? b : a;
  const double turn = AngleDifference(b.heading_rad, a.heading_rad);
  auto beyond = [&](const Footprint& inner, const Footprint& outer, double side) {
    for (const Eigen::Vector2d& p : SoleCorners(inner, sole[inner.foot]))
      if (side * (p - outer.position.head<2>()).dot(LeftOf(outer.heading_rad)) <= 0.0) return true;
    return false;
  };
  return (turn >= 0.0 && beyond(left, right, 1.0)) || (turn <= 0.0 && beyond(right, left, -1.0));
}

// Moves each footprint outward, a little at a time, while its sole overlaps the previous one's or
// crosses its line. Only turning on the spot or nearly so needs it.
void KeepSolesApart(const FootstepRequest& r, FootstepPlan* plan) {
  const bool has_sole = r.sole[0].front_m + r.sole[0].heel_m > 0.0 && r.sole[1].front_m + r.sole[1].heel_m > 0.0;
  if (!has_sole) return;
  const double nudge = 0.002 * r.leg_length_m, most = 0.5 * r.leg_length_m;
  std::vector<Footprint>& F = plan->footprints;
  for (size_t k = 1; k < F.size(); ++k) {
    Footprint& b = F[k];
    const Eigen::Vector2d out = LeftOf(b.heading_rad) * (b.foot == 0 ? 1.0 : -1.0);
    while (SolesOverlap(SoleCorners(F[k - 1], r.sole[F[k - 1].foot]), SoleCorners(b, r.sole[b.foot])) ||
           SolesCross(F[k - 1], b, r.sole)) {
      if (b.widened_m >= most) {
        plan->warnings.push_back(r.source + ": footprint " + std::to_string(k) +
                                 " still touches the one before it after moving it out by " + Metres(b.widened_m));
        break;
      }
      b.position.head<2>() += nudge * out;
      b.widened_m += nudge;
    }
    if (b.widened_m > 0.0) ++plan->widened_steps;
  }
}

// Puts a footprint's sole (the request's sole rectangle of that foot, the one the soles-apart check
// uses) on the ground: pitched to the slope under the middle of the sole (up to kMaxGroundPitchDeg),
// then raised until no point along the sole, heel to tip, is under the ground (a sole over a stair
// nosing rests on the nosing). Its position stays where the planner put it. The
// ground is looked for up to kGroundReachLegs above `below_z`, where the walk last stood.
constexpr int kSoleSamples = 9;
// How far a footprint may slide along its heading to get its whole sole onto one level, leg lengths.
constexpr double kEdgeSlideLegs = 0.15;
// Ground kept level behind a heel, leg lengths (about 6 cm), where the tread allows it and the slide
// reaches it: a foot stepping down past an edge then has room to come down before its heel is at the
// riser, instead of dropping the riser's height in the swing's last frames; stepping up, its heel
// passes the nosing earlier. Tried in kHeelRoomSteps steps down to none.
constexpr double kHeelRoomLegs = 0.07;
constexpr int kHeelRoomSteps = 4;
// Ground ahead of the toes kept below kSwingClimbSlope, leg lengths (about 18 cm): a riser up to about
// a quarter of a leg high in front of them is far enough away for the swing to climb it.
constexpr double kToeRoomLegs = 0.2;
constexpr int kToeRoomSamples = 16;
// A sole is on one level when the ground under it departs from a plane by at most this, metres.
constexpr double kSoleFlatness = 0.005;

// How far the ground under a sole, heel to tip, departs from the line that fits it best: a few
// millimetres on a floor or a ramp, a riser's height across an edge.
double SoleUnevenness(const PathPolyline& path, const FootstepRequest& r, const FootstepPlan& plan,
                      const Eigen::Vector2d& centre, const Eigen::Vector2d& dir, double length, double top) {
  double t[kSoleSamples], h[kSoleSamples], mt = 0.0, mh = 0.0;
  for (int k = 0; k < kSoleSamples; ++k) {
    t[k] = length * (double(k) / (kSoleSamples - 1) - 0.5);
    h[k] = GroundHeightAt(path, plan.segments, r.ground, centre + t[k] * dir, top);
    mt += t[k] / kSoleSamples;
    mh += h[k] / kSoleSamples;
  }
  double stt = 0.0, sth = 0.0;
  for (int k = 0; k < kSoleSamples; ++k) stt += (t[k] - mt) * (t[k] - mt), sth += (t[k] - mt) * (h[k] - mh);
  const double slope = stt > 0.0 ? sth / stt : 0.0;
  double worst = 0.0;
  for (int k = 0; k < kSoleSamples; ++k) worst = std::max(worst, std::abs(h[k] - (mh + slope * (t[k] - mt))));
  return worst;
}

void PlaceOnGround(const PathPolyline& path, const FootstepRequest& r, size_t index, double below_z, FootstepPlan* plan,
                   Footprint* f) {
  const Eigen::Vector2d dir = DirectionOf(f->heading_rad);
  const SoleRectangle& sole = r.sole[f->foot];
  const double mid = 0.5 * (sole.front_m - sole.heel_m), length = sole.front_m + sole.heel_m;
  const double top = below_z + kGroundReachLegs * r.leg_length_m;
  // A sole across an edge would stand on the nosing with its heel in the air (or its toes in the
  // riser): the footprint slides along its heading, as little as it can, until the whole sole is on
  // one level. Beyond the slide it rests on the nosing. The level is wanted to reach some way behind
  // the heel too (kHeelRoom), less where the tread is too short for it.
  auto flat = [&](double d, double room) {
    return SoleUnevenness(path, r, *plan, f->position.head<2>() + (mid + d - 0.5 * room) * dir, dir, length + room,
                          top) <= kSoleFlatness;
  };
  // Stepping up, the toes want room before the riser as the heel does stepping down: a foot whose
  // toes stand at a riser must lift its height before it moves forward, a pop of several metres a
  // second at 240 fps. The footprint slides for it (as far as both rooms together) on the level under
  // its ankle, where the planner put it, or onto the other level its sole spans where the step from
  // the footprint before stays within a step's climb (a slide onto the next tread of a stair would
  // make a step of two risers). Where no slide gives the room, it is placed as without it.
  const double ahead = kToeRoomLegs * r.leg_length_m;
  // Ground at `along` metres from the footprint's position along its heading.
  auto ground_at = [&](double along) {
    return GroundHeightAt(path, plan->segments, r.ground, f->position.head<2>() + along * dir, top);
  };
  const double own_level = ground_at(0.0), heel_level = ground_at(-sole.heel_m), toe_level = ground_at(sole.front_m);
  auto on_level = [](double a, double b) { return std::abs(a - b) <= kSoleFlatness; };
  auto allowed = [&](double level) {
    if (on_level(level, own_level)) return true;
    return (on_level(level, heel_level) || on_level(level, toe_level)) &&
           std::abs(level - below_z) <= r.limits.max_rise_per_step * r.leg_length_m;
  };
  auto climbable = [&](double d) {
    const double level = ground_at(mid + d);
    const Eigen::Vector2d tip = f->position.head<2>() + (sole.front_m + d) * dir;
    return allowed(level) &&
           ClimbFloor(path, plan->segments, r.ground, tip, dir, ahead, kToeRoomSamples, top) - level <= kSoleFlatness;
  };
  const double room = kHeelRoomLegs * r.leg_length_m;
  if (length > 0.0 && !(flat(0.0, room) && climbable(0.0))) {
    const double step = 0.005 * r.leg_length_m, most = kEdgeSlideLegs * r.leg_length_m;
    double found = 0.0;
    bool placed = false;
    for (int toes = 1; toes >= 0 && !placed; --toes) {
      auto fits = [&](double d, double behind) { return flat(d, behind) && (!toes || climbable(d)); };
      for (int k = kHeelRoomSteps; k >= 0 && !placed; --k) {
        const double behind = room * k / kHeelRoomSteps;
        if (fits(0.0, behind)) {  // As much room as this tread gives, in place.
          placed = true;
          break;
        }
        const double reach = toes ? ahead + room : most;
        for (double d = step; d <= reach + 1e-12 && !placed; d += step)
          for (double signed_d : {-d, d})
            if (!placed && fits(signed_d, behind)) found = signed_d, placed = true;
      }
    }
    if (found != 0.0) {
      f->position.head<2>() += found * dir;
      f->trajectory_m += found;
      f->arc_m += found;
      f->slid_m = found;
    }
  }
  const Eigen::Vector2d centre = f->position.head<2>() + mid * dir;
  if (!r.ground->Cast(centre, top).hit) {
    std::ostringstream msg;
    msg.precision(2);
    msg << std::fixed << r.source << ": ground: footprint " << index << " at (" << centre.x() << ", " << centre.y()
        << ") has no ground under it; it stands at the path's height";
    plan->warnings.push_back(msg.str());
  }
  Eigen::Vector3d normal;
  double zc = GroundHeightAt(path, plan->segments, r.ground, centre, top, &normal);
  double slope = -(normal.x() * dir.x() + normal.y() * dir.y()) / normal.z();
  const double limit = std::tan(kMaxGroundPitchDeg * M_PI / 180.0);
  if (std::abs(slope) > limit + 1e-12) {
    std::ostringstream msg;
    msg.precision(1);
    msg << std::fixed << r.source << ": ground: footprint " << index << " at (" << centre.x() << ", " << centre.y()
        << ") stands on a slope of " << std::atan(std::abs(slope)) * 180.0 / M_PI
        << " degrees along its heading, steeper than the " << kMaxGroundPitchDeg << " degrees a foot is pitched to";
    if (!r.clamp) throw Error(msg.str() + "; change the path or allow clamping");
    plan->warnings.push_back(msg.str() + "; pitched to " + std::to_string(int(kMaxGroundPitchDeg)) + " degrees");
    slope = std::copysign(limit, slope);
  }
  double lift = 0.0;
  for (int k = 0; k < kSoleSamples && length > 0.0; ++k) {
    const double t = length * (double(k) / (kSoleSamples - 1) - 0.5);
    lift = std::max(lift, GroundHeightAt(path, plan->segments, r.ground, centre + t * dir, top) - (zc + slope * t));
  }
  zc += lift;
  f->pitch_rad = std::atan(slope);
  f->ground_z = zc - slope * mid;
  f->position.z() = f->ground_z;
}

}  // namespace

int SegmentAt(const std::vector<SegmentPlan>& segments, double s) {
  int k = 0;
  for (size_t i = 1; i < segments.size(); ++i)
    if (s >= segments[i].start_m) k = int(i);
  return k;
}

double GroundHeight(const PathPolyline& path, const std::vector<SegmentPlan>& segments, double s) {
  const double rise = segments.empty() ? 0.0 : segments[size_t(SegmentAt(segments, s))].rise_m;
  return path.At(s).position.z() + rise;
}

double GroundHeightAt(const PathPolyline& path, const std::vector<SegmentPlan>& segments, const GroundSurface* ground,
                      const Eigen::Vector2d& xy, double top, Eigen::Vector3d* normal) {
  if (normal != nullptr) *normal = Eigen::Vector3d::UnitZ();
  if (ground == nullptr) return GroundHeight(path, segments, path.Project(xy));
  const GroundHit hit = ground->Cast(xy, top);
  if (!hit.hit) return path.At(path.Project(xy)).position.z();
  if (normal != nullptr) *normal = hit.normal;
  return hit.z;
}

double ClimbFloor(const PathPolyline& path, const std::vector<SegmentPlan>& segments, const GroundSurface* ground,
                  const Eigen::Vector2d& from, const Eigen::Vector2d& dir, double reach, int samples, double top) {
  double floor = -std::numeric_limits<double>::infinity();
  for (int k = 1; k <= samples; ++k) {
    const double x = reach * k / samples;
    floor = std::max(floor, GroundHeightAt(path, segments, ground, from + x * dir, top) - kSwingClimbSlope * x);
  }
  return floor;
}

FootstepPlan PlanFootsteps(const PathPolyline& path, const FootstepRequest& r) {
  if (!(r.leg_length_m > 0.0) || !std::isfinite(r.leg_length_m))
    throw Error(r.source + ": the rig's leg length must be positive (got " + std::to_string(r.leg_length_m) + ")");
  if (r.segments.empty()) throw Error(r.source + ": no segments; give at least one (start_m 0)");
  if (!r.segment_step_widths_m.empty() && r.segment_step_widths_m.size() != r.segments.size())
    throw Error(r.source + ": one step width per segment is needed");
  const double turn_deg = r.limits.max_turn_per_step_deg;
  if (!(turn_deg >= kMinTurnPerStepDeg && turn_deg <= kMaxTurnPerStepDeg)) {
    std::ostringstream msg;
    msg << r.source << ": the turn limit per step (max_turn_per_step_deg) must be between " << kMinTurnPerStepDeg
        << " and " << kMaxTurnPerStepDeg << " degrees (got " << turn_deg << ")";
    throw Error(msg.str());
  }
  const double leg = r.leg_length_m;
  const double total = path.length();
  FootstepPlan plan;
  plan.max_turn_per_step_deg = turn_deg;
  plan.start = r.start;
  plan.end = r.end;
  plan.sole[0] = r.sole[0];
  plan.sole[1] = r.sole[1];

  // Starts first: a segment's length depends on where the next one starts.
  for (size_t k = 0; k < r.segments.size(); ++k) {
    const StepSegment& in = r.segments[k];
    CheckFinite(r, k, "start_m", in.start_m);
    if (k == 0 && std::abs(in.start_m) > 1e-9)
      throw Error(Where(r, k, "start_m") + " must be 0 (the first segment starts where the path does)");
    if (k > 0 && !(in.start_m > r.segments[k - 1].start_m))
      throw Error(Where(r, k, "start_m") + " = " + Metres(in.start_m) + " must be greater than segments[" +
                  std::to_string(k - 1) + "].start_m");
    if (!(in.start_m < total))
      throw Error(Where(r, k, "start_m") + " = " + Metres(in.start_m) + " is not before the end of the path (" +
                  Metres(total) + " long)");
  }
  std::vector<double> wanted(r.segments.size(), 0.0);
  const double lo = r.limits.min_step_length * leg, hi = r.limits.max_step_length * leg;
  for (size_t k = 0; k < r.segments.size(); ++k) {
    const StepSegment& in = r.segments[k];
    CheckFinite(r, k, "step_length_m", in.step_length_m);
    CheckFinite(r, k, "step_height_m", in.step_height_m);
    CheckFinite(r, k, "rise_m", in.rise_m);
    if (!(in.step_length_m > 0.0)) throw Error(Where(r, k, "step_length_m") + " must be positive");
    if (in.step_height_m < 0.0) throw Error(Where(r, k, "step_height_m") + " must not be negative");

    SegmentPlan seg;
    seg.index = int(k);
    seg.start_m = in.start_m;
    seg.end_m = k + 1 < r.segments.size() ? r.segments[k + 1].start_m : total;
    seg.requested_step_length_m = in.step_length_m;
    seg.step_width_m = r.segment_step_widths_m.empty() ? r.step_width_m : r.segment_step_widths_m[k];
    wanted[k] = Limit(r, k, "step_length_m", in.step_length_m, lo, hi, "leg length " + Metres(leg), &plan,
                      &seg.clamped);
    seg.step_height_m = Limit(r, k, "step_height_m", in.step_height_m, 0.0, r.limits.max_step_height * leg,
                              "half a leg length", &plan, &seg.clamped);
    seg.rise_m = in.rise_m;
    if (k > 0) {
      const double prev = plan.segments[k - 1].rise_m, step = r.limits.max_rise_per_step * leg;
      seg.rise_m = prev + Limit(r, k, "rise_m", in.rise_m - prev, -step, step,
                                "height change from the previous segment, at most 0.3 leg lengths", &plan,
                                &seg.clamped);
    }
    plan.segments.push_back(seg);
  }

  // The body's trajectory: each corner rounded for the longest step walked within reach of it.
  const double max_turn = turn_deg * M_PI / 180.0;
  const double longest = *std::max_element(wanted.begin(), wanted.end());
  double widest = 0.0;
  for (const SegmentPlan& seg : plan.segments) widest = std::max(widest, seg.step_width_m);
  auto step_at = [&](double s) {
    const double reach = longest / max_turn;
    double step = 0.0;
    for (size_t k = 0; k < plan.segments.size(); ++k)
      if (plan.segments[k].start_m - reach <= s && s <= plan.segments[k].end_m + reach)
        step = std::max(step, wanted[k]);
    return step > 0.0 ? step : longest;
  };
  // Below half the step width the inner foot would step backwards: such a corner is turned on the spot.
  plan.trajectory = BodyTrajectory::Round(path, step_at, max_turn, 0.5 * widest);
  const BodyTrajectory& traj = plan.trajectory;
  const std::vector<BodyTrajectory::Corner>& corners = traj.corners();

  // A whole number of steps per segment, along the walking distance: the nearest count, then fewer or
  // more if that leaves the limits.
  std::vector<double> seg_from(plan.segments.size(), 0.0), seg_len(plan.segments.size(), 0.0);
  std::vector<RampLayout> ramps(plan.segments.size());
  for (size_t k = 0; k < plan.segments.size(); ++k) {
    SegmentPlan& seg = plan.segments[k];
    const double from = traj.DistanceOfPathArc(seg.start_m);
    const double to = k + 1 < plan.segments.size() ? traj.DistanceOfPathArc(seg.end_m) : traj.length();
    seg_from[k] = from;
    const double len = seg_len[k] = to - from;
    RampLayout& ramp = ramps[k];
    ramp.ramp_in = k == 0 && r.start == WalkEnd::kStanding;
    ramp.ramp_out = k + 1 == plan.segments.size() && r.end == WalkEnd::kStanding;
    if (!ramp.ramp_in && !ramp.ramp_out) {
      int n = std::max(1, int(std::lround(len / wanted[k])));
      if (len / n > hi) n = int(std::ceil(len / hi - 1e-9));
      if (len / n < lo && n > 1) n = std::max(1, int(std::floor(len / lo + 1e-9)));
      seg.step_count = n;
      continue;
    }
    // The shorter steps next to a standing end make the count a search: the step count whose full
    // step is nearest the wanted one within the limits, else the one nearest the limits.
    const int least = ramp.ramp_in && ramp.ramp_out ? 1 : 0;
    const int most = least + int(std::ceil(len / lo)) + 4;
    double best_cost = 1e300;
    int best = least;
    for (int inner = least; inner <= most; ++inner) {
      const double step = len / ramp.Units(inner);
      const double outside = std::max({0.0, lo - step, step - hi});
      const double cost = outside > 0.0 ? 1e6 + outside : std::abs(step - wanted[k]);
      if (cost < best_cost) best_cost = cost, best = inner;
    }
    seg.step_count = best + 1;
  }

  auto add = [&](double centre_d, int foot, int segment) {
    const double d = centre_d - r.sole_center_offset_m;
    const BodyTrajectory::Sample at = traj.At(d);
    Footprint f;
    f.foot = foot;
    f.segment = segment;
    f.arc_m = at.path_arc_m;
    f.trajectory_m = d;
    f.heading_rad = traj.Heading(d, 0.3 * leg);
    SegmentPlan& seg = plan.segments[size_t(segment)];
    const Eigen::Vector2d centre = at.position.head<2>();
    const Eigen::Vector2d side = LeftOf(f.heading_rad) * (foot == 0 ? 0.5 : -0.5) * seg.step_width_m;
    f.ground_z = at.position.z() + seg.rise_m;
    f.position = Eigen::Vector3d(centre.x() + side.x(), centre.y() + side.y(), f.ground_z);
    for (const BodyTrajectory::Corner& c : corners)
      if (c.tight() && centre_d >= c.start_m && centre_d <= c.end_m) f.turning = true;
    if (f.turning) {
      ++seg.turning_steps;
      ++plan.turning_steps;
    }
    if (r.ground != nullptr) {
      // Where the walk last stood: the previous footprint, or the path itself for the first.
      const double below_z = plan.footprints.empty() ? at.position.z() : plan.footprints.back().ground_z;
      PlaceOnGround(path, r, plan.footprints.size(), below_z, &plan, &f);
    }
    plan.footprints.push_back(f);
  };
  // Laying out again (more steps for a corner) must not repeat the ground's warnings.
  const size_t warnings_before_lay = plan.warnings.size();
  auto lay = [&]() {
    plan.footprints.clear();
    plan.warnings.resize(warnings_before_lay);
    plan.turning_steps = 0;
    for (SegmentPlan& seg : plan.segments) {
      const RampLayout& ramp = ramps[size_t(seg.index)];
      const double units = ramp.ramp_in || ramp.ramp_out ? ramp.Units(seg.step_count - 1) : seg.step_count;
      seg.step_length_m = seg_len[size_t(seg.index)] / units;
      seg.turning_steps = 0;
    }
    // Mid-stride, the trailing foot stands one step behind the first footprint, on the trajectory's
    // extension; standing, it stands beside it.
    const SegmentPlan& first = plan.segments.front();
    if (r.start == WalkEnd::kStanding)
      add(seg_from[0], 1, 0);
    else
      add(seg_from[0] + 0.5 * first.step_length_m - first.step_length_m, 1, 0);
    int foot = 0;
    for (const SegmentPlan& seg : plan.segments) {
      const RampLayout& ramp = ramps[size_t(seg.index)];
      const double from = seg_from[size_t(seg.index)];
      if (!ramp.ramp_in && !ramp.ramp_out) {
        for (int j = 0; j < seg.step_count; ++j) {
          add(from + seg.step_length_m * (j + 0.5), foot, seg.index);
          foot = 1 - foot;
        }
        continue;
      }
      const int inner = seg.step_count - 1;
      double centre = from + (ramp.ramp_in ? 0.0 : 0.5 * seg.step_length_m);
      for (int j = 0; j <= inner; ++j) {
        if (j > 0) centre += ramp.Factor(j, inner) * seg.step_length_m;
        // Rounding must not move the stop off the end.
        if (j == inner && ramp.ramp_out) centre = from + seg_len[size_t(seg.index)];
        add(centre, foot, seg.index);
        foot = 1 - foot;
      }
      if (ramp.ramp_out) add(centre, foot, seg.index);  // The trailing foot closes beside the leading one.
    }
  };
  // More steps in a segment where one of its steps turns the feet by more than the limit (a step of
  // walking distance x through a corner turns by at most x / its wanted radius, so this ends).
  const double tolerance = 1e-9;
  for (int round = 0;; ++round) {
    lay();
    std::vector<char> more(plan.segments.size(), 0);
    bool any = false;
    for (size_t k = 1; k < plan.footprints.size(); ++k) {
      const Footprint &a = plan.footprints[k - 1], &b = plan.footprints[k];
      if (std::abs(AngleDifference(b.heading_rad, a.heading_rad)) <= max_turn + tolerance) continue;
      const SegmentPlan &sa = plan.segments[size_t(a.segment)], &sb = plan.segments[size_t(b.segment)];
      more[size_t(sa.step_length_m > sb.step_length_m ? a.segment : b.segment)] = 1;
      any = true;
    }
    if (!any) break;
    if (round >= 64) {
      // Without convergence (it has not been seen), the bound: no step longer than a corner allows.
      for (size_t k = 0; k < plan.segments.size(); ++k)
        for (const BodyTrajectory::Corner& c : corners)
          plan.segments[k].step_count = std::max(plan.segments[k].step_count,
                                                 int(std::ceil(seg_len[k] / (max_turn * c.wanted_radius_m))));
      lay();
      break;
    }
    for (size_t k = 0; k < plan.segments.size(); ++k) plan.segments[k].step_count += more[k];
  }

  for (size_t k = 0; k < plan.segments.size(); ++k) {
    SegmentPlan& seg = plan.segments[k];
    const StepSegment& in = r.segments[k];
    const double len = seg_len[k];
    seg.stretch = seg.step_length_m / in.step_length_m;
    if (seg.step_length_m < lo - 1e-9) {
      const std::string msg = Where(r, k, "") + " is " + Metres(len) + " long, shorter than the shortest step (" +
                              Metres(lo) + ")";
      if (!r.clamp) throw Error(msg + "; make it longer or merge it with a neighbour");
      plan.warnings.push_back(msg + "; it gets one short step");
      seg.clamped = true;
    }
    if (std::abs(seg.stretch - 1.0) > 0.1)
      plan.warnings.push_back(Where(r, k, "") + ": steps of " + Metres(seg.step_length_m) + " instead of " +
                              Metres(in.step_length_m) + " to fit " + std::to_string(seg.step_count) +
                              " whole steps in " + Metres(len));
  }
  KeepSolesApart(r, &plan);
  // A footprint moved outward stands on other ground.
  for (size_t k = 0; r.ground != nullptr && k < plan.footprints.size(); ++k) {
    Footprint& f = plan.footprints[k];
    if (f.widened_m <= 0.0) continue;
    const double below_z = k == 0 ? f.ground_z : plan.footprints[k - 1].ground_z;
    PlaceOnGround(path, r, k, below_z, &plan, &f);
  }
  // The segments' rise is checked per segment; a ground from the scene is checked per footprint.
  for (size_t k = 1; r.ground != nullptr && k < plan.footprints.size(); ++k) {
    const double dz = plan.footprints[k].ground_z - plan.footprints[k - 1].ground_z;
    if (std::abs(dz) > r.limits.max_rise_per_step * leg + 1e-9) {
      const std::string msg = r.source + ": ground: footprint " + std::to_string(k) + " is " + Metres(dz) +
                              " above footprint " + std::to_string(k - 1) + ", more than a step can climb (" +
                              Metres(r.limits.max_rise_per_step * leg) + ", 0.3 leg lengths)";
      if (!r.clamp) throw Error(msg + "; change the path or the ground");
      plan.warnings.push_back(msg + "; the walk steps it anyway");
    }
  }
  plan.landing_step_height_m.assign(plan.footprints.size(), 0.0);
  for (size_t k = 0; k < plan.footprints.size(); ++k) {
    const double here = plan.segments[size_t(plan.footprints[k].segment)].step_height_m;
    const double before = k > 0 ? plan.segments[size_t(plan.footprints[k - 1].segment)].step_height_m : here;
    plan.landing_step_height_m[k] = std::max(here, before);
  }
  return plan;
}

}  // namespace walktune
