#include "walktune/path/footstep_planner.h"

#include <algorithm>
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

// Puts a footprint's sole on the ground: pitched to the slope under the middle of the sole (up to
// kMaxGroundPitchDeg), then raised until no point along the sole, heel to toe, is under the ground (a
// sole over a stair nosing rests on the nosing). Its position stays where the planner put it. The
// ground is looked for up to kGroundReachLegs above `below_z`, where the walk last stood.
void PlaceOnGround(const PathPolyline& path, const FootstepRequest& r, size_t index, double below_z, FootstepPlan* plan,
                   Footprint* f) {
  const Eigen::Vector2d dir = DirectionOf(f->heading_rad);
  const Eigen::Vector2d centre = f->position.head<2>() + r.sole_center_offset_m * dir;
  const double top = below_z + kGroundReachLegs * r.leg_length_m;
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
  constexpr int kSoleSamples = 9;
  double lift = 0.0;
  for (int k = 0; k < kSoleSamples && r.sole_length_m > 0.0; ++k) {
    const double t = r.sole_length_m * (double(k) / (kSoleSamples - 1) - 0.5);
    lift = std::max(lift, GroundHeightAt(path, plan->segments, r.ground, centre + t * dir, top) - (zc + slope * t));
  }
  zc += lift;
  f->pitch_rad = std::atan(slope);
  f->ground_z = zc - slope * r.sole_center_offset_m;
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

FootstepPlan PlanFootsteps(const PathPolyline& path, const FootstepRequest& r) {
  if (!(r.leg_length_m > 0.0) || !std::isfinite(r.leg_length_m))
    throw Error(r.source + ": the rig's leg length must be positive (got " + std::to_string(r.leg_length_m) + ")");
  if (r.segments.empty()) throw Error(r.source + ": no segments; give at least one (start_m 0)");
  if (!r.segment_step_widths_m.empty() && r.segment_step_widths_m.size() != r.segments.size())
    throw Error(r.source + ": one step width per segment is needed");
  const double leg = r.leg_length_m;
  const double total = path.length();
  FootstepPlan plan;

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
    const double lo = r.limits.min_step_length * leg, hi = r.limits.max_step_length * leg;
    const double wanted = Limit(r, k, "step_length_m", in.step_length_m, lo, hi, "leg length " + Metres(leg),
                                &plan, &seg.clamped);
    seg.step_height_m = Limit(r, k, "step_height_m", in.step_height_m, 0.0, r.limits.max_step_height * leg,
                              "half a leg length", &plan, &seg.clamped);
    seg.rise_m = in.rise_m;
    if (k > 0) {
      const double prev = plan.segments[k - 1].rise_m, step = r.limits.max_rise_per_step * leg;
      seg.rise_m = prev + Limit(r, k, "rise_m", in.rise_m - prev, -step, step,
                                "height change from the previous segment, at most 0.3 leg lengths", &plan,
                                &seg.clamped);
    }

    // A whole number of steps: the nearest count, then fewer or more if that leaves the limits.
    const double len = seg.end_m - seg.start_m;
    int n = std::max(1, int(std::lround(len / wanted)));
    if (len / n > hi) n = int(std::ceil(len / hi - 1e-9));
    if (len / n < lo && n > 1) n = std::max(1, int(std::floor(len / lo + 1e-9)));
    seg.step_count = n;
    seg.step_length_m = len / n;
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
                              Metres(in.step_length_m) + " to fit " + std::to_string(n) + " whole steps in " +
                              Metres(len));
    plan.segments.push_back(seg);
  }

  auto add = [&](double centre_s, int foot, int segment) {
    const double s = centre_s - r.sole_center_offset_m;
    Footprint f;
    f.foot = foot;
    f.segment = segment;
    f.arc_m = s;
    f.heading_rad = path.SmoothHeading(s, 0.3 * leg);
    const SegmentPlan& seg = plan.segments[size_t(segment)];
    const Eigen::Vector2d centre = path.At(s).position.head<2>();
    const Eigen::Vector2d side = LeftOf(f.heading_rad) * (foot == 0 ? 0.5 : -0.5) * seg.step_width_m;
    f.ground_z = path.At(s).position.z() + seg.rise_m;
    f.position = Eigen::Vector3d(centre.x() + side.x(), centre.y() + side.y(), f.ground_z);
    if (r.ground != nullptr) {
      // Where the walk last stood: the previous footprint, or the path itself for the first.
      const double below_z = plan.footprints.empty() ? path.At(s).position.z() : plan.footprints.back().ground_z;
      PlaceOnGround(path, r, plan.footprints.size(), below_z, &plan, &f);
    }
    plan.footprints.push_back(f);
  };
  // The trailing foot stands one step behind the first footprint, on the path's extension.
  const SegmentPlan& first = plan.segments.front();
  add(first.start_m + 0.5 * first.step_length_m - first.step_length_m, 1, 0);
  int foot = 0;
  for (const SegmentPlan& seg : plan.segments) {
    for (int j = 0; j < seg.step_count; ++j) {
      add(seg.start_m + seg.step_length_m * (j + 0.5), foot, seg.index);
      foot = 1 - foot;
    }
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
