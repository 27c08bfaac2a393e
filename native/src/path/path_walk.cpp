#include "walktune/path/path_walk.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "../procedure/walk_frame.h"
#include "walktune/error.h"
#include "walktune/library/gait_library_index.h"
#include "walktune/library/library_query_job.h"

namespace walktune {
namespace {

using procedure_internal::AxisAngle;
using procedure_internal::ChannelCurves;
using procedure_internal::FrameTargets;
using procedure_internal::kDeg;

// Samples of a swing's clearance envelope along its chord.
constexpr int kEnvelopeSamples = 64;
// Samples of a swing's route through a turn (about a degree of its turn each at the turn limit).
constexpr int kRouteSamples = 48;
// Part of the swing at each end over which the envelope blends into the footprints' own heights, so a
// riser right in front of a planted toe cannot make the foot jump at lift-off.
constexpr double kEnvelopeEndBlend = 0.08;
// Clearance kept between the swing foot's sole and the ground it passes over, metres.
constexpr double kGroundMargin = 0.01;
constexpr double kExact = 1e-7;  // "Exactly on the footprint", metres (rounding only).
// Half-width of the smooth floor that keeps a lifting toe above the ground, in leg lengths (about 2 cm):
// where the swing foot's own lift takes over from the floor the ankle's vertical speed changes over
// this much height instead of in one frame.
constexpr double kToeFloorSoftness = 0.025;
// Lift (fraction of the step height) over which that smoothing widens from none: in stance and at
// lift-off the floor is exact, so a rolling toe stays exactly on its planted point.
constexpr double kToeFloorSoftLift = 0.1;
// How far ahead of a swinging foot's toes their floor looks for a riser, leg lengths, in samples.
constexpr double kToeConeLegs = 0.2;
constexpr int kToeConeSamples = 8;
// Rate of the time grid the swing floors' lift is smoothed on, Hz (independent of the frame rate).
constexpr double kRaiseGridHz = 240.0;
// Step down (leg lengths, about 11 cm) at which a swing's way along it leads its progress the most
// (see `along`).
constexpr double kStepDownLegs = 0.12;
// Length of a swing's approach to its landing, leg lengths (about 27 cm): ground its sole passes over
// there, higher than the landing, makes the swing a step down however low the take-off was, the more
// the closer that ground is to the landing (see SwingEnvelope::landing_drop).
constexpr double kLandingApproachLegs = 0.3;
// The same ahead of a swing's toes at lift-off, leg lengths (about 7 cm): a riser closer than this,
// which a tread too short for the toes' room leaves (footstep_planner.cpp, kToeRoomLegs), makes the
// swing lift before it moves forward, at most by kTakeOffLag (see SwingEnvelope::takeoff_climb).
constexpr double kTakeOffApproachLegs = 0.08;
// Largest lag of a swing's way along behind its progress at lift-off, as the exponent's excess over 1
// (the way goes as progress^1.5 at first). A square (1) took the toes over such a riser as smoothly,
// but the forward motion caught up harder: the terrain's peak ankle acceleration on the Rigify
// metarig went from 1.13 to 1.37 times MoCap's.
constexpr double kTakeOffLag = 0.5;
// Largest half-width of the smooth maximum of a swing ankle's height curve and its clearance envelope,
// in leg lengths (about 4 cm).
constexpr double kSwingFloorSoftness = 0.05;
// Width of the smooth minimum that lowers the pelvis to keep the feet in reach, in leg lengths (the
// procedure's own is procedure_internal::kReachSoftness).
constexpr double kPathReachSoftness = 0.08;

// Vertical distance from a joint to the ground under it when the foot stands on ground pitched by
// `pitch` (the joint is `height` above the sole, square to it).
double OverPitched(double height, double pitch) { return pitch == 0.0 ? height : height / std::cos(pitch); }

double Smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

// How far a swing's clearance envelope is its own (1) rather than the footprints' heights (0) at
// progress p: it blends into them over kEnvelopeEndBlend at each end.
double EndBlend(double p) { return Smoothstep(p / kEnvelopeEndBlend) * Smoothstep((1.0 - p) / kEnvelopeEndBlend); }

// Smooth maximum of a height and a floor: the floor itself while it binds by more than `width`, the
// height once it is more than `width` above, and a parabola between (never below either; C1). A
// zero width is the hard maximum.
double SoftFloor(double height, double floor, double width) {
  const double x = height - floor;
  if (x <= -width) return floor;
  if (x >= width) return height;
  return floor + (x + width) * (x + width) / (4.0 * width);
}

// v[first..last] widened to its largest within `reach` samples either side and then smoothed by a
// Gaussian of `sigma` samples over that reach: never below any sample's own value. With
// narrow_at_ends the reach shrinks to nothing at first and last, which keep their values, and the
// Gaussian narrows with it (the same number of deviations in reach): a kernel cut short at its
// full width would take in each sample its reach grows to with a weight near its peak, so a high
// value ahead (a riser a toe must clear) would turn the result within a sample once it came into
// reach. Without narrow_at_ends the samples beyond the ends repeat the end ones. Writes out[first..last].
void SmoothUpperEnvelope(const std::vector<double>& v, int first, int last, double sigma, int reach,
                         bool narrow_at_ends, std::vector<double>* out) {
  auto widest = [&](int at, int r) {
    double most = 0.0;
    for (int i = std::max(first, at - r); i <= std::min(last, at + r); ++i) most = std::max(most, v[size_t(i)]);
    return most;
  };
  std::vector<double> widened(size_t(last - first + 1));
  for (int k = first; k <= last; ++k) widened[size_t(k - first)] = widest(k, reach);
  for (int k = first; k <= last; ++k) {
    const int r = narrow_at_ends ? std::min({reach, k - first, last - k}) : reach;
    const double deviation = r == reach ? sigma : sigma * double(r) / double(reach);
    double sum = 0.0, weight = 0.0;
    for (int j = k - r; j <= k + r; ++j) {
      const int at = std::clamp(j, first, last);
      const double w = r == 0 ? 1.0 : std::exp(-0.5 * ((j - k) / deviation) * ((j - k) / deviation));
      sum += w * (r == reach ? widened[size_t(at - first)] : widest(at, r));
      weight += w;
    }
    (*out)[size_t(k)] = sum / weight;
  }
}

// Time warp of a step next to a standing end (u in [0, 1]): the gait's phase starts (or stops) with
// zero speed and zero acceleration, so every joint is at rest on the walk's first (last) frame, and
// joins the neighbouring step at its ordinary rate. Starting: g(u) = 3u^3 - 2u^4 (g'(1) = 1);
// stopping: 1 - g(1 - u); both: the quintic smoothstep.
double EaseStep(double u, bool from_rest, bool to_rest) {
  if (from_rest && to_rest) return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
  if (from_rest) return u * u * u * (3.0 - 2.0 * u);
  if (to_rest) {
    const double v = 1.0 - u;
    return 1.0 - v * v * v * (3.0 - 2.0 * v);
  }
  return u;
}

// Channels the gait weight eases towards the standing pose. Horizontal pelvis offsets go to zero (the
// pelvis over the feet's midpoint); the others to their mean over a cycle, the gait's own posture (a
// slight lean, bent elbows) without its oscillation.
constexpr int kStandingCentre[] = {kChPelvisSurge, kChPelvisHeight, kChPelvisSway,  kChPelvisYaw,
                                   kChPelvisRoll,  kChPelvisTilt,   kChSpinePitch,  kChSpineTwist,
                                   kChSpineSideBend, kChHeadPitch,  kChHeadYaw};
constexpr int kStandingArm[] = {kChClavicleSwing, kChShoulderSwing, kChShoulderAbduction, kChElbowFlex,
                                kChWristFlex};
constexpr int kMeanSamples = 32;
// The body smoothing's taps: offsets spread evenly over kSmoothingReach standard deviations either side
// (the Gaussian's weight beyond is under 1%), no farther apart than the floors' time grid
// (kRaiseGridHz) and at least kMinSmoothingTaps a side. Where a channel's curve turns sharply (at an
// extreme key), coarser taps crossed the turn one by one and the smoothed curve turned in steps, one
// per tap: 6 a side, 21 ms apart, made a toe jump 1.2 m/s going down stairs.
constexpr int kMinSmoothingTaps = 6;
constexpr double kSmoothingReach = 2.5;
constexpr int kSwingChannels = 5;

// Mean of a channel over one cycle: the centre value (both halves) or the left curve (sided).
double CycleMean(const ChannelCurves& c, int channel) {
  double sum = 0.0;
  for (int i = 0; i < kMeanSamples; ++i) {
    const double p = (i + 0.5) / kMeanSamples;
    sum += ChannelIsSided(channel) ? c.Left(channel, p) : c.Value(channel, p);
  }
  return sum / kMeanSamples;
}

// Body progress along the trajectory, as walking distance over time: through the midpoint of the two footprints
// of each contact at its time. Mid-stride walks keep the straight lines between contacts (so a cut
// walk stays what it was); a walk with a standing end gets a monotone cubic (Fritsch-Carlson) with
// zero speed at that end, so the body accelerates from rest and comes to rest without a speed jump
// at the start or stop steps. Its first (last) step is a quartic instead, with zero acceleration at
// the rest end too (the far end keeps the cubic's position and speed).
struct BodyProgress {
  std::vector<double> t, arc, slope;  // Per contact 1 .. M - 1.
  bool cubic = false, rest_start = false, rest_end = false;

  double At(double time, int step, double u) const {
    const size_t a = size_t(step - 1), b = size_t(step);
    if (!cubic) return arc[a] + (arc[b] - arc[a]) * u;
    const double h = t[b] - t[a];
    const double s = std::clamp((time - t[a]) / h, 0.0, 1.0);
    const bool from_rest = rest_start && a == 0, to_rest = rest_end && b + 1 == t.size();
    const double span = arc[b] - arc[a];
    if (from_rest && to_rest) return arc[a] + span * EaseStep(s, true, true);
    // p(v) = c3 v^3 + c4 v^4 from the rest end: p(1) = span, p'(1) = the far end's speed.
    auto from_end = [&](double v, double far_speed) {
      const double c4 = far_speed - 3.0 * span, c3 = 4.0 * span - far_speed;
      return v * v * v * (c3 + c4 * v);
    };
    if (from_rest) return arc[a] + from_end(s, slope[b] * h);
    if (to_rest) return arc[b] - from_end(1.0 - s, slope[a] * h);
    return procedure_internal::Hermite(arc[a], arc[b], slope[a] * h, slope[b] * h, s);
  }
};

BodyProgress BuildBodyProgress(const std::vector<Footprint>& F, const std::vector<double>& contact_time, bool rest_start,
                               bool rest_end) {
  BodyProgress p;
  const int M = int(F.size());
  p.cubic = rest_start || rest_end;
  p.rest_start = rest_start;
  p.rest_end = rest_end;
  for (int j = 1; j < M; ++j) {
    p.t.push_back(contact_time[size_t(j)]);
    p.arc.push_back(0.5 * (F[size_t(j - 1)].trajectory_m + F[size_t(j)].trajectory_m));
  }
  const size_t n = p.t.size();
  std::vector<double> d(n > 1 ? n - 1 : 0);
  for (size_t k = 0; k + 1 < n; ++k) d[k] = (p.arc[k + 1] - p.arc[k]) / (p.t[k + 1] - p.t[k]);
  p.slope.assign(n, 0.0);
  for (size_t k = 0; k < n; ++k) {
    if (k == 0 || k + 1 == n) {
      p.slope[k] = d.empty() ? 0.0 : d[k == 0 ? 0 : n - 2];
    } else if (d[k - 1] * d[k] > 0.0) {
      // Mean of the neighbouring slopes, kept within three times the smaller: monotone, no overshoot.
      const double mean = 0.5 * (d[k - 1] + d[k]);
      const double limit = 3.0 * std::min(std::abs(d[k - 1]), std::abs(d[k]));
      p.slope[k] = std::copysign(std::min(std::abs(mean), limit), mean);
    }
  }
  if (rest_start) p.slope.front() = 0.0;
  if (rest_end) p.slope.back() = 0.0;
  return p;
}

// Where a rig's foot touches the ground: the planted ankle and toe (ball) heights and the toe's offset
// from the ankle in the walking frame (the rig faced along +Y).
struct FootGeometry {
  bool has_toe = false;
  Eigen::Vector3d toe_offset = Eigen::Vector3d::Zero();
  double ankle_height = 0.0, toe_height = 0.0;
  double heel_length = 0.0, toe_length = 0.0;  // Sole span behind and ahead of the ankle.
};

FootGeometry FootOf(const WalkRig& rig, int s) {
  FootGeometry g;
  const LimbRoles& limb = rig.roles.side[s];
  g.ankle_height = rig.ankle_height_m[s];
  g.toe_height = g.ankle_height;
  if (limb.toe >= 0) {
    g.has_toe = true;
    g.toe_offset = rig.faced_rest_positions[size_t(limb.toe)] - rig.faced_rest_positions[size_t(limb.ankle)];
    g.toe_height = g.ankle_height + g.toe_offset.z();
    g.toe_length = g.toe_offset.head<2>().norm();
  } else {
    g.toe_length = 0.15 * rig.leg_length_m;
  }
  // A heel is not a joint; about a third of the ankle-to-ball length sits behind the ankle.
  g.heel_length = 0.35 * g.toe_length;
  return g;
}

// The sole the planner keeps clear of the other foot's: the heel behind the ankle, the toes beyond
// the ball by as much again, and a human foot's width (about 0.6 of the ankle-to-ball length).
SoleRectangle SoleOf(const FootGeometry& g) {
  SoleRectangle sole;
  sole.heel_m = g.heel_length;
  sole.front_m = g.toe_length + g.heel_length;
  sole.half_width_m = 0.3 * g.toe_length;
  return sole;
}

// The ground a swing passes over, as the lowest ankle height that keeps the sole clear at each
// progress along the chord from its start to its end footprint.
struct SwingEnvelope {
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();
  double za = 0.0, zb = 0.0;       // Ground of the two footprints.
  double ha = 0.0, dh = 0.0;       // Heading at the start and its change.
  double pa = 0.0, pb = 0.0;       // Ground pitch of the two footprints.
  double top = 0.0;                // Highest ground under the swing (footprints included).
  // How far the swing steps down onto its landing: from its take-off, or from ground its sole passes
  // over in its last kLandingApproachLegs where that is more, each sample's height over the landing
  // scaled down in proportion to its distance from it. Scaled, so that a low block a step before
  // the landing (which the swing's apex clears) counts little, and the lead does not start or stop
  // as an edge moves into or out of the approach.
  double landing_drop = 0.0;
  // How far the ground ahead of the toes rises at lift-off: the ground under the sole's tip over the
  // swing's first kTakeOffApproachLegs, above the take-off, scaled down as landing_drop is.
  double takeoff_climb = 0.0;
  double height = 0.0;             // Asked-for apex above `top`.
  Eigen::Vector2d outward = Eigen::Vector2d::Zero();  // Away from the body, for the lateral swing.
  std::array<double, kEnvelopeSamples + 1> ankle_min{};
  // Where the swing foot goes through a turn (SwingGround at even steps of progress), with the length
  // walked to each point; empty where the path has no corners (the chord).
  std::vector<Eigen::Vector2d> route;
  std::vector<double> route_m;

  // The swing foot's ground point at `progress`: along the route by its length, so the foot's speed
  // is the progress channel's wherever the trajectory turns tighter than its walking distance (and
  // its spin turns) instead of stepping where a corner starts or ends.
  Eigen::Vector2d Ground(double progress) const {
    progress = std::clamp(progress, 0.0, 1.0);
    if (route.empty() || !(route_m.back() > 0.0)) return a + progress * (b - a);
    const double at = progress * route_m.back();
    const size_t i = std::min(size_t(std::upper_bound(route_m.begin(), route_m.end(), at) - route_m.begin()),
                              route_m.size() - 1);
    if (i == 0) return route.front();
    const double span = route_m[i] - route_m[i - 1];
    const double u = span > 0.0 ? (at - route_m[i - 1]) / span : 1.0;
    return route[i - 1] + u * (route[i] - route[i - 1]);
  }

  double Min(double p) const {
    const double x = std::clamp(p, 0.0, 1.0) * kEnvelopeSamples;
    const int i = std::min(int(x), kEnvelopeSamples - 1);
    const double u = x - i;
    return ankle_min[size_t(i)] * (1.0 - u) + ankle_min[size_t(i + 1)] * u;
  }
};

// Ground point under a swinging ankle at `progress` from footprint a to b. Through a turn it follows the
// body's trajectory at the lateral offset of the two footprints (the chord between them cuts across
// the stance foot on the inside of a curve); on a path without corners the trajectory is straight and
// the chord is that path.
Eigen::Vector2d SwingGround(const BodyTrajectory& t, const Footprint& a, const Footprint& b, double progress,
                            double leg) {
  const Eigen::Vector2d pa = a.position.head<2>(), pb = b.position.head<2>();
  if (t.corners().empty()) return pa + progress * (pb - pa);
  const double window = 0.3 * leg;  // The planner's heading window.
  auto beside = [&](double d, double lateral) {
    return Eigen::Vector2d(t.At(d).position.head<2>() + LeftOf(t.Heading(d, window)) * lateral);
  };
  auto lateral = [&](const Footprint& f) {
    const Eigen::Vector2d off = f.position.head<2>() - t.At(f.trajectory_m).position.head<2>();
    return off.dot(LeftOf(t.Heading(f.trajectory_m, window)));
  };
  const double la = lateral(a), lb = lateral(b);
  const Eigen::Vector2d xy = beside(a.trajectory_m + progress * (b.trajectory_m - a.trajectory_m),
                                    la + progress * (lb - la));
  // What rounding leaves at the ends is blended out, so the swing leaves and lands exactly on them.
  return xy + (1.0 - progress) * (pa - beside(a.trajectory_m, la)) + progress * (pb - beside(b.trajectory_m, lb));
}

SwingEnvelope BuildEnvelope(const PathPolyline& path, const FootstepPlan& plan, const GroundSurface* surface,
                            double margin, double reach, const Footprint& from, const Footprint& to, int side,
                            double height, const FootGeometry& foot, double leg) {
  const SoleRectangle sole = SoleOf(foot);
  SwingEnvelope e;
  e.a = from.position.head<2>();
  e.b = to.position.head<2>();
  e.za = from.ground_z;
  e.zb = to.ground_z;
  e.ha = from.heading_rad;
  e.dh = AngleDifference(to.heading_rad, from.heading_rad);
  e.pa = from.pitch_rad;
  e.pb = to.pitch_rad;
  e.height = height;
  const Eigen::Vector2d chord = e.b - e.a;
  const double length = chord.norm();
  const double chord_heading = length > 1e-9 ? HeadingOf(chord) : e.ha;
  e.outward = LeftOf(chord_heading) * (side == 0 ? 1.0 : -1.0);

  if (!plan.trajectory.corners().empty()) {
    for (int i = 0; i <= kRouteSamples; ++i) {
      e.route.push_back(SwingGround(plan.trajectory, from, to, double(i) / kRouteSamples, leg));
      e.route_m.push_back(i == 0 ? 0.0 : e.route_m.back() + (e.route[size_t(i)] - e.route[size_t(i - 1)]).norm());
    }
  }
  std::array<double, kEnvelopeSamples + 1> ground{}, under{};
  e.top = std::max(e.za, e.zb);
  const double reach_top = e.top + reach;  // Higher geometry is overhead.
  for (int i = 0; i <= kEnvelopeSamples; ++i) {
    const double p = double(i) / kEnvelopeSamples;
    // Where the swing foot goes (SwingGround), not the chord: through a turn they differ.
    const Eigen::Vector2d centre = e.Ground(p);
    const Eigen::Vector2d dir = DirectionOf(e.ha + p * e.dh);
    // The margin ahead of the toes fades out towards the footprints as the envelope blends into them:
    // a sole the planner stood just short of the next riser (a stair tread) would otherwise see that
    // riser in the swing's last frames and be lifted as it lands.
    const double ahead = sole.front_m + kGroundMargin * EndBlend(p);
    double g = -1e300, tip = 0.0;
    constexpr int kSpanSamples = 7;
    for (int k = 0; k < kSpanSamples; ++k) {
      const double d = -sole.heel_m + (sole.heel_m + ahead) * k / (kSpanSamples - 1);
      tip = GroundHeightAt(path, plan.segments, surface, centre + d * dir, reach_top);
      g = std::max(g, tip);
    }
    ground[size_t(i)] = g;
    under[size_t(i)] = GroundHeightAt(path, plan.segments, surface, centre, reach_top);
    e.top = std::max(e.top, g);
    const double nearness = 1.0 - (1.0 - p) * length / (kLandingApproachLegs * leg);
    if (nearness > 0.0) e.landing_drop = std::max(e.landing_drop, nearness * (g - e.zb));
    const double near_start = 1.0 - p * length / (kTakeOffApproachLegs * leg);
    if (near_start > 0.0) e.takeoff_climb = std::max(e.takeoff_climb, near_start * (tip - e.za));
  }
  e.landing_drop = std::max(e.landing_drop, e.za - e.zb);
  if (surface != nullptr) {
    // The apex clears the highest geometry by the margin, or the segment's height if that is more.
    const double over = e.top - std::max(e.za, e.zb);
    e.height = std::max(height, over + margin) - over;
  }
  for (int i = 0; i <= kEnvelopeSamples; ++i) {
    const double p = double(i) / kEnvelopeSamples;
    double need = -1e300;
    for (int k = 0; k <= kEnvelopeSamples; ++k) {
      const double q = double(k) / kEnvelopeSamples;
      need = std::max(need, ground[size_t(k)] - kSwingClimbSlope * std::abs(p - q) * length);
    }
    const double w = EndBlend(p);
    // Near its ends the swing foot stands over its own footprint: on a ground from the scene, over
    // that footprint's height (a straight line from one to the other would dip into the landing tread).
    const double ends = surface == nullptr ? e.za + p * (e.zb - e.za) : (p < 0.5 ? e.za : e.zb);
    double floor = w * need + (1.0 - w) * ends;
    if (surface != nullptr) {
      // That footprint's height is only the ground near it when the swing does not pass over a step
      // there: a swing down two treads whose landing slid just past a nosing still has the higher tread
      // under its ankle. The ground under the ankle itself is never given up; over each sample's
      // neighbours, so the interpolation between samples cannot cut a nosing (the ends are the
      // footprints' own points, on their level).
      double below = under[size_t(i)];
      if (i > 0 && i < kEnvelopeSamples) below = std::max({below, under[size_t(i - 1)], under[size_t(i + 1)]});
      // Past an edge the ankle comes down no steeper than the envelope's slope, as the sole does, and
      // not a riser's height within a sample; near the ends only as far as there is room.
      double cone = below;
      for (int k = 0; k <= kEnvelopeSamples; ++k)
        cone = std::max(cone,
                        under[size_t(k)] - kSwingClimbSlope * std::abs(p - double(k) / kEnvelopeSamples) * length);
      floor = std::max(floor, below + w * (cone - below));
    }
    e.ankle_min[size_t(i)] = foot.ankle_height + floor;
  }
  return e;
}

// Library (or default) parameters for a step of that length and height (metres), with the step's own
// length and height written in, in leg lengths and within the parameters' bounds, and where the step
// lies against the library's walks (side, optional). A length or height that is not a number (which
// the planner reports) asks for a plain walk.
std::vector<double> StepParams(const GaitLibraryIndex* library, double length_m, double height_m, double leg,
                               LibrarySide* side) {
  double length_rel = std::clamp(length_m / leg, Param(kStepLength).lower, Param(kStepLength).upper);
  double height_rel = std::clamp(height_m / leg, Param(kStepHeight).lower, Param(kStepHeight).upper);
  if (!std::isfinite(length_rel) || !std::isfinite(height_rel)) {
    length_rel = 0.8;
    height_rel = 0.1;
  }
  std::vector<double> v = DefaultParams();
  if (side != nullptr) *side = LibrarySide::kInside;
  if (library != nullptr) {
    LibraryQueryResult result;
    LibraryQueryJob job;
    job.index = library;
    job.step_length = length_rel;
    job.step_height = height_rel;
    job.values = v.data();
    job.values_size = kParamCount;
    job.result = &result;
    job.Run();
    if (side != nullptr && result.has(kQueryOutsideHull)) {
      const SiteNormalization& n = library->normalization();
      const Eigen::Vector2d away =
          n.Normalize(Eigen::Vector2d(length_rel, height_rel)) - n.Normalize(result.answered_at);
      if (std::abs(away.x()) >= std::abs(away.y()))
        *side = away.x() > 0.0 ? LibrarySide::kLonger : LibrarySide::kShorter;
      else
        *side = away.y() > 0.0 ? LibrarySide::kHigher : LibrarySide::kLower;
    }
  }
  v[kStepLength] = length_rel;
  v[kStepHeight] = height_rel;
  for (int i = 0; i < kParamCount; ++i) v[size_t(i)] = std::clamp(v[size_t(i)], Param(i).lower, Param(i).upper);
  return v;
}

void CheckLibrary(const GaitLibraryIndex* library, const std::string& source) {
  if (library != nullptr && library->dimension() != kParamCount)
    throw Error(source + ": the gait library holds " + std::to_string(library->dimension()) +
                " values per sample, not the " + std::to_string(kParamCount) + " walk parameters");
  if (library != nullptr && library->site_count() == 0) throw Error(source + ": the gait library is empty");
}

void Extend(FrameRange* r, int frame, char* closed) {
  if (*closed) return;
  if (r->empty()) {
    r->first = r->last = frame;
  } else if (r->last == frame - 1) {
    r->last = frame;
  } else {
    *closed = 1;
  }
}

}  // namespace

const char* LibrarySideName(LibrarySide side) {
  switch (side) {
    case LibrarySide::kInside: return "inside";
    case LibrarySide::kLonger: return "longer";
    case LibrarySide::kHigher: return "higher";
    case LibrarySide::kShorter: return "shorter";
    case LibrarySide::kLower: return "lower";
  }
  return "?";
}

double StepSeconds(double leg_length_m, double step_height_m, double rise_m) {
  const double leg = std::max(leg_length_m, 1e-3);
  const double high = std::max(0.0, step_height_m / leg - 0.15);
  return 0.55 * std::sqrt(leg / 0.85) * (1.0 + 1.5 * high) * (1.0 + 0.8 * std::abs(rise_m) / leg);
}

FootstepPlan PlanPathFootsteps(const WalkRig& rig, const PathPolyline& path, const std::vector<StepSegment>& segments,
                               const GaitLibraryIndex* library, const PathWalkOptions& options) {
  CheckLibrary(library, options.source);
  const double leg = rig.leg_length_m;
  FootstepRequest request;
  request.segments = segments;
  request.leg_length_m = leg;
  request.limits = options.limits;
  request.clamp = options.clamp;
  request.source = options.source;
  request.start = options.start;
  request.end = options.end;
  request.ground = options.ground;
  const FootGeometry left = FootOf(rig, 0), right = FootOf(rig, 1);
  request.sole_center_offset_m =
      0.25 * ((left.toe_length - left.heel_length) + (right.toe_length - right.heel_length));
  request.sole[0] = SoleOf(left);
  request.sole[1] = SoleOf(right);
  for (const StepSegment& s : segments) {
    // Only the width is needed here; out-of-range requests are reported by the planner itself.
    const std::vector<double> p = StepParams(library, s.step_length_m, s.step_height_m, leg, nullptr);
    request.segment_step_widths_m.push_back(p[kStepWidth] * leg);
  }
  return PlanFootsteps(path, request);
}

std::vector<Eigen::Vector3d> PlannedToePositions(const WalkRig& rig, const FootstepPlan& plan) {
  const FootGeometry foot[2] = {FootOf(rig, 0), FootOf(rig, 1)};
  std::vector<Eigen::Vector3d> out;
  for (const Footprint& f : plan.footprints) {
    const FootGeometry& g = foot[f.foot];
    if (f.pitch_rad != 0.0) {
      // The foot pitched to the ground about its ankle: the toe's ground point under the pitched toe.
      const Eigen::Vector3d ankle = f.position + Eigen::Vector3d(0, 0, OverPitched(g.ankle_height, f.pitch_rad));
      const Eigen::Vector3d toe = ankle + AxisAngle(f.heading_rad, Eigen::Vector3d::UnitZ()) *
                                              (AxisAngle(f.pitch_rad, Eigen::Vector3d::UnitX()) * g.toe_offset);
      out.push_back(toe - Eigen::Vector3d(0, 0, OverPitched(g.toe_height, f.pitch_rad)));
      continue;
    }
    const Eigen::Vector3d offset = AxisAngle(f.heading_rad, Eigen::Vector3d::UnitZ()) * g.toe_offset;
    out.push_back(f.position + Eigen::Vector3d(offset.x(), offset.y(), 0.0));
  }
  return out;
}

PathWalk SynthesizePathWalk(const WalkRig& rig, const PathPolyline& path, const std::vector<StepSegment>& segments,
                            const GaitLibraryIndex* library, const PathWalkOptions& options) {
  if (!(options.fps > 0.0) || !std::isfinite(options.fps) || options.fps > 1000.0)
    throw Error(options.source + ": fps must be in (0, 1000] (got " + std::to_string(options.fps) + ")");
  if (!(options.step_seconds >= 0.0) || !std::isfinite(options.step_seconds))
    throw Error(options.source + ": step_seconds must be 0 (cadence model) or positive");
  if (options.hold_start_frames < 0 || options.hold_start_frames > kMaxHoldFrames)
    throw Error(options.source + ": hold_start_frames must be in [0, " + std::to_string(kMaxHoldFrames) + "] (got " +
                std::to_string(options.hold_start_frames) + ")");
  if (options.hold_end_frames < 0 || options.hold_end_frames > kMaxHoldFrames)
    throw Error(options.source + ": hold_end_frames must be in [0, " + std::to_string(kMaxHoldFrames) + "] (got " +
                std::to_string(options.hold_end_frames) + ")");
  if (!(options.body_smoothing_s >= 0.0 && options.body_smoothing_s <= kMaxBodySmoothingSeconds))
    throw Error(options.source + ": body smoothing must be in [0, " + std::to_string(kMaxBodySmoothingSeconds) +
                "] s (got " + std::to_string(options.body_smoothing_s) + ")");
  const bool rest_start = options.start == WalkEnd::kStanding, rest_end = options.end == WalkEnd::kStanding;
  if (options.hold_start_frames > 0 && !rest_start)
    throw Error(options.source + ": hold_start_frames holds the standing pose; it needs a standing start");
  if (options.hold_end_frames > 0 && !rest_end)
    throw Error(options.source + ": hold_end_frames holds the standing pose; it needs a standing end");
  PathWalk walk;
  walk.plan = PlanPathFootsteps(rig, path, segments, library, options);
  walk.warnings = walk.plan.warnings;
  const std::vector<Footprint>& F = walk.plan.footprints;
  const BodyTrajectory& trajectory = walk.plan.trajectory;
  const int M = int(F.size());  // Footprint 0 stands before the path; the walk runs from 1 to M - 1.
  const double leg = rig.leg_length_m;
  const FootGeometry foot[2] = {FootOf(rig, 0), FootOf(rig, 1)};
  for (int s = 0; s < 2; ++s) {
    walk.ankle_height_m[s] = foot[s].ankle_height;
    walk.toe_height_m[s] = foot[s].toe_height;
  }

  // Swings, one per footprint it lands on (k >= 2), with their clearance envelopes. With a ground from
  // the scene the envelope sets the step height: the geometry under the swing plus the margin.
  std::map<int, SwingEnvelope> envelopes;  // Keyed by the footprint the swing leaves.
  for (int k = 2; k < M; ++k) {
    const int s = F[size_t(k)].foot;
    SwingEnvelope& e = envelopes[k - 2];
    e = BuildEnvelope(path, walk.plan, options.ground, kGroundClearanceLegs * leg, kGroundReachLegs * leg,
                      F[size_t(k - 2)], F[size_t(k)], s, walk.plan.landing_step_height_m[size_t(k)], foot[s], leg);
    if (options.ground != nullptr)
      walk.plan.landing_step_height_m[size_t(k)] = e.top - std::max(e.za, e.zb) + e.height;
  }

  // Steps i = 1 .. M - 2 go from the contact of footprint i to that of i + 1; the foot landing on
  // i + 1 swings during step i, from footprint i - 1.
  const int step_count = M - 2;
  std::vector<std::vector<double>> step_params(size_t(std::max(step_count, 1)));
  std::vector<double> contact_time(static_cast<size_t>(M), 0.0);
  int beyond_count = 0, full_count = 0, short_count = 0;
  for (int i = 1; i <= step_count; ++i) {
    PathWalkStep st;
    st.from_footprint = i;
    // The ground the step covers: a turning step is short. The closing step of a standing end lands
    // beside the other foot: its length is the swing's.
    const int behind = rest_end && i == step_count ? i - 1 : i;
    st.step_length_m = std::abs(walk.plan.trajectory.Covered(F[size_t(i + 1)].trajectory_m) -
                                walk.plan.trajectory.Covered(F[size_t(behind)].trajectory_m));
    st.step_height_m = walk.plan.landing_step_height_m[size_t(i + 1)];
    st.rise_m = F[size_t(i + 1)].ground_z - F[size_t(i - 1)].ground_z;
    st.seconds = options.step_seconds > 0.0 ? options.step_seconds : StepSeconds(leg, st.step_height_m, st.rise_m);
    // The library is asked for the gait of the segment the step lands in: a start, stop or turning step
    // is a shortened step of that gait (the library's short steps are other, slower walks, whose trunk
    // and arms move differently), with its own length written in.
    const double gait_length_m = walk.plan.segments[size_t(F[size_t(i + 1)].segment)].step_length_m;
    step_params[size_t(i - 1)] = StepParams(library, gait_length_m, st.step_height_m, leg, &st.library_side);
    step_params[size_t(i - 1)][kStepLength] =
        std::clamp(st.step_length_m / leg, Param(kStepLength).lower, Param(kStepLength).upper);
    // The steps into and out of standing and the turning steps are shorter than their segments' full
    // steps by design, so shorter than the library's walks is news only for a full step.
    const double full = std::min(walk.plan.segments[size_t(F[size_t(behind)].segment)].step_length_m,
                                 walk.plan.segments[size_t(F[size_t(i + 1)].segment)].step_length_m);
    st.shortened = st.step_length_m < full - 1e-6 * leg;
    if (st.library_side == LibrarySide::kLonger || st.library_side == LibrarySide::kHigher) ++beyond_count;
    if (!st.shortened) {
      ++full_count;
      if (st.library_side == LibrarySide::kShorter) ++short_count;
    }
    contact_time[size_t(i + 1)] = contact_time[size_t(i)] + st.seconds;
    walk.steps.push_back(st);
  }
  if (step_count < 1) throw Error(options.source + ": the path holds a single footprint; make it longer");
  contact_time[0] = -walk.steps.front().seconds;
  // A step lower than the library's walks is not reported: its own height is written into its
  // parameters, so the closest walk lends it no more than its style, and low steps over flat ground
  // are the common case (the panel's default step height is below the default library's walks).
  if (beyond_count > 0)
    walk.warnings.push_back(std::to_string(beyond_count) + " of " + std::to_string(step_count) +
                            " steps are longer or higher than the gait library's walks; they use its closest walk");
  if (short_count > 0)
    walk.warnings.push_back(std::to_string(short_count) + " of " + std::to_string(full_count) +
                            " full steps are shorter than the gait library's walks; they use its closest walk");

  const double total = contact_time[size_t(M - 1)];
  // A standing end gets a frame at the last contact itself (the time is held there), so the walk ends
  // in the standing pose.
  const int walk_frames = rest_end ? int(std::ceil(total * options.fps - 1e-9)) + 1
                                   : int(std::floor(total * options.fps + 1e-9)) + 1;
  const int hold_start = options.hold_start_frames;
  const int frame_count = hold_start + walk_frames + options.hold_end_frames;
  if (double(frame_count) * rig.joint_count > 2e8) throw Error(options.source + ": the walk is too long to hold");

  // Parameters at each contact: the mean of the two steps it joins; they blend smoothly across a step.
  std::vector<std::vector<double>> contact_params(static_cast<size_t>(M));
  for (int j = 1; j <= M - 1; ++j) {
    const int before = std::clamp(j - 2, 0, step_count - 1), after = std::clamp(j - 1, 0, step_count - 1);
    contact_params[size_t(j)].resize(kParamCount);
    for (int k = 0; k < kParamCount; ++k)
      contact_params[size_t(j)][size_t(k)] =
          0.5 * (step_params[size_t(before)][size_t(k)] + step_params[size_t(after)][size_t(k)]);
  }

  walk.footprints.resize(size_t(M));
  std::vector<Eigen::Vector3d> planted_toe(static_cast<size_t>(M));
  const std::vector<Eigen::Vector3d> toe_positions = PlannedToePositions(rig, walk.plan);
  for (int j = 0; j < M; ++j) {
    PathWalkFootprint& out = walk.footprints[size_t(j)];
    out.footprint = F[size_t(j)];
    const FootGeometry& g = foot[F[size_t(j)].foot];
    out.toe_position = toe_positions[size_t(j)];
    planted_toe[size_t(j)] =
        out.toe_position + Eigen::Vector3d(0, 0, OverPitched(g.toe_height, F[size_t(j)].pitch_rad));
    out.contact_seconds = contact_time[size_t(j)];
    out.contact_frame =
        hold_start + std::clamp(int(std::ceil(contact_time[size_t(j)] * options.fps - 1e-9)), 0, walk_frames - 1);
  }
  std::vector<char> ankle_closed(static_cast<size_t>(M), 0), toe_closed(static_cast<size_t>(M), 0);

  Motion& m = walk.motion;
  m.frame_count = frame_count;
  m.joint_count = rig.joint_count;
  m.fps = options.fps;
  m.translations.assign(size_t(frame_count) * size_t(rig.joint_count), Eigen::Vector3d::Zero());
  m.rotations.assign(size_t(frame_count) * size_t(rig.joint_count), Eigen::Quaterniond::Identity());
  std::vector<FrameTargets> frame_targets(static_cast<size_t>(frame_count));
  std::vector<double> params(kParamCount);
  ChannelCurves curves;
  FrameTargets f;
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  std::vector<std::array<int, 2>> swing_frames(size_t(M), {frame_count, -1});
  const BodyProgress body = BuildBodyProgress(F, contact_time, rest_start, rest_end);
  // The gait weight: 0 in the standing pose, 1 in the full gait; it eases in over the first two steps
  // of a standing start and out over the last two of a standing end (the quintic smoothstep: no speed
  // and no acceleration at rest).
  const double ease_in_until = contact_time[size_t(std::min(3, M - 1))];
  const double ease_out_from = contact_time[size_t(std::max(1, M - 3))];
  // Where the gait is at a time: its step, the step's (warped) progress, phase, parameter blend and
  // gait weight, with the parameters and channel curves there. Before the first contact and after the
  // last, a mid-stride end runs the gait's phase on (its parameters held), a standing end stands.
  struct GaitAt {
    int step = 1;
    double u = 0.0, phase = 0.0, blend = 0.0, weight = 1.0;
    double t = 0.0;       // The time, held at a standing end's contact.
    double run_on = 0.0;  // Seconds past a mid-stride end (negative before the start).
  };
  auto gait_at = [&](double t, GaitAt* g, std::vector<double>* q, ChannelCurves* c) {
    if (rest_start || rest_end) t = std::clamp(t, 0.0, total);
    int step = 1;
    while (step < step_count && t >= contact_time[size_t(step + 1)]) ++step;
    const double T = contact_time[size_t(step + 1)] - contact_time[size_t(step)];
    double raw = (t - contact_time[size_t(step)]) / T;
    const bool run_on = (raw < 0.0 && step == 1 && !rest_start) || (raw > 1.0 && step == step_count && !rest_end);
    g->t = t;
    g->run_on = 0.0;
    if (run_on) g->run_on = raw < 0.0 ? t - contact_time[size_t(step)] : t - contact_time[size_t(step + 1)];
    if (!run_on) raw = std::clamp(raw, 0.0, 1.0);
    g->step = step;
    g->u = run_on ? raw : EaseStep(raw, rest_start && step == 1, rest_end && step == step_count);
    g->weight = 1.0;
    if (rest_start) g->weight *= EaseStep(std::clamp(t / ease_in_until, 0.0, 1.0), true, true);
    if (rest_end) g->weight *= EaseStep(std::clamp((total - t) / (total - ease_out_from), 0.0, 1.0), true, true);
    g->phase = 0.5 * (step - 1) + 0.5 * g->u;
    g->blend = Smoothstep(g->u);
    const std::vector<double>& qa = contact_params[size_t(step)];
    const std::vector<double>& qb = contact_params[size_t(step + 1)];
    for (int k = 0; k < kParamCount; ++k) (*q)[size_t(k)] = qa[size_t(k)] + (qb[size_t(k)] - qa[size_t(k)]) * g->blend;
    c->Build(q->data());
    // The tuned timings join at the keys with different slopes, and turn the motion round within a frame
    // or two where they arrive fast at an extreme: the path walk makes every channel's timing C1 and
    // no sharper than its mean rate at rests. Where a channel passes a key (non-zero slope), the two
    // eases meeting there take their mean, so its speed does not jump; where it turns or rests there
    // (zero slope: an extreme, a foot landing or leaving the ground, the lift's apex), both are at
    // least 0, so it arrives and leaves no faster than its mean rate.
    for (int ch = 0; ch < kChannelCount; ++ch)
      for (int k = 0; k < kKeyCount; ++k) {
        double& in = c->ease[ch][(k + kIntervalCount - 1) % kIntervalCount][1];
        double& out = c->ease[ch][k][0];
        if (c->tangents[ch][k] != 0.0) {
          in = out = 0.5 * (in + out);
        } else {
          in = std::max(in, 0.0);
          out = std::max(out, 0.0);
        }
      }
  };
  // The body's channels (trunk, head, arms) at a gait point, eased towards the standing pose by its
  // weight. The full gait takes the channels as they are (weight 1 leaves them bit for bit).
  auto body_channels = [&](const GaitAt& g, const ChannelCurves& c, double arm[2][kChannelCount],
                           double trunk[kChannelCount]) {
    for (int s = 0; s < 2; ++s) {
      const double own = s == 0 ? g.phase : g.phase - 0.5;
      for (int ch : kStandingArm) {
        const double value = c.Left(ch, own);
        const double mean = g.weight < 1.0 ? CycleMean(c, ch) : 0.0;
        arm[s][ch] = g.weight < 1.0 ? mean + g.weight * (value - mean) : value;
      }
    }
    for (int ch : kStandingCentre) {
      const double value = c.Value(ch, g.phase);
      const bool horizontal = ch == kChPelvisSurge || ch == kChPelvisSway;
      const double rest = g.weight < 1.0 && !horizontal ? CycleMean(c, ch) : 0.0;
      trunk[ch] = g.weight < 1.0 ? rest + g.weight * (value - rest) : value;
    }
  };
  // Where the body is carried at a gait point: its walking distance along the trajectory (past a
  // mid-stride end it runs on at the end's speed), its heading there, and the pelvis's horizontal
  // position (the lead ahead of the feet, the sway and surge of `trunk`).
  auto body_along = [&](const GaitAt& g) {
    auto at = [&](double time, int step, double u) {
      if (body.cubic) return body.At(time, step, u);
      const double a = 0.5 * (F[size_t(step - 1)].trajectory_m + F[size_t(step)].trajectory_m);
      const double b = 0.5 * (F[size_t(step)].trajectory_m + F[size_t(step + 1)].trajectory_m);
      return a + (b - a) * u;
    };
    if (g.run_on == 0.0) return at(g.t, g.step, g.u);
    const double T = contact_time[size_t(g.step + 1)] - contact_time[size_t(g.step)];
    const double u_end = g.run_on < 0.0 ? 0.0 : 1.0, du = 1e-3;
    const double end = at(contact_time[size_t(g.step)] + u_end * T, g.step, u_end);
    const double near = at(contact_time[size_t(g.step)] + (u_end + (g.run_on < 0.0 ? du : -du)) * T, g.step,
                           u_end + (g.run_on < 0.0 ? du : -du));
    return end + (end - near) / (du * T) * std::abs(g.run_on);
  };
  auto body_xy = [&](const GaitAt& g, const std::vector<double>& q, const double trunk[kChannelCount],
                     double* heading) {
    const double along = body_along(g);
    *heading = trajectory.Heading(along, 0.3 * leg);
    const double lead = g.weight < 1.0 ? q[kPelvisLead] * g.weight : q[kPelvisLead];
    return Eigen::Vector2d(trajectory.At(along).position.head<2>() + LeftOf(*heading) * (trunk[kChPelvisSway] * leg) +
                           DirectionOf(*heading) * ((trunk[kChPelvisSurge] + lead) * leg));
  };
  // A foot's own channels at a gait point: foot progress (with its cycles), lift as a fraction of the
  // step height, lateral swing, and the foot's and toes' pitch (radians, eased by the gait weight).
  auto swing_channels = [&](const GaitAt& g, const ChannelCurves& c, const std::vector<double>& q, int s,
                            double out[kSwingChannels]) {
    const double own = s == 0 ? g.phase : g.phase - 0.5;
    out[0] = c.Left(kChFootProgress, own);
    out[1] = c.Left(kChFootLift, own) / q[kStepHeight];
    out[2] = c.Left(kChFootLateral, own);
    out[3] = c.Left(kChFootPitch, own) * kDeg * g.weight;
    out[4] = c.Left(kChToePitch, own) * kDeg * g.weight;
  };
  // The body's channels and path are smoothed over time (a Gaussian of options.body_smoothing_s,
  // sampled at fixed offsets so the motion does not depend on the frame rate): the parameters blend
  // from step to step, the body's progress bends at the contacts, and the fitted curves still turn
  // sharply at their extremes, each within a frame or two.
  std::vector<double> tap_offset, tap_weight;
  if (options.body_smoothing_s > 0.0) {
    const int taps = std::max(kMinSmoothingTaps,
                              int(std::ceil(kSmoothingReach * options.body_smoothing_s * kRaiseGridHz)));
    for (int j = -taps; j <= taps; ++j) {
      const double x = kSmoothingReach * double(j) / taps;
      tap_offset.push_back(x * options.body_smoothing_s);
      tap_weight.push_back(std::exp(-0.5 * x * x));
    }
    double sum = 0.0;
    for (double w : tap_weight) sum += w;
    for (double& w : tap_weight) w /= sum;
  }
  // Scratch for the gait at the smoothing's taps, shared by every sum over them.
  std::vector<double> tap_params(kParamCount);
  ChannelCurves tap_curves;
  // Calls take(weight, gait point) for each tap of the smoothing around t, its offsets scaled by
  // `scale` (1: the full kernel); the gait point's parameters and curves are tap_params, tap_curves.
  auto for_each_tap = [&](double t, double scale, auto&& take) {
    for (size_t j = 0; j < tap_offset.size(); ++j) {
      GaitAt g;
      gait_at(t + scale * tap_offset[j], &g, &tap_params, &tap_curves);
      take(tap_weight[j], g);
    }
  };
  // A foot's channels are smoothed like the body, but the kernel narrows to nothing as `room` (seconds
  // to the contact it must keep exact) runs out. Eased in, not clamped: where the kernel starts to
  // narrow its rate of change would step from 0, which bends the foot's speed there by about the
  // smoothing's width times its acceleration.
  auto smoothed_foot = [&](double t, double room, int s, double out[kSwingChannels]) {
    const double x = std::clamp(room / (kSmoothingReach * options.body_smoothing_s), 0.0, 1.0);
    const double narrow = x * (2.0 - x);
    double tap[kSwingChannels];
    for (int k = 0; k < kSwingChannels; ++k) out[k] = 0.0;
    for_each_tap(t, narrow, [&](double w, const GaitAt& g) {
      swing_channels(g, tap_curves, tap_params, s, tap);
      for (int k = 0; k < kSwingChannels; ++k) out[k] += w * tap[k];
    });
  };
  // A swing keeps its lift-off and landing exact (the swing of the foot that swings in a step spans
  // that step): its room is the time to the nearer of the two.
  auto smoothed_swing = [&](double t, int step, int s, double out[kSwingChannels]) {
    smoothed_foot(t, std::min(t - contact_time[size_t(step)], contact_time[size_t(step + 1)] - t), s, out);
  };
  // The smoothed lift at the swing's apex (its own phase three quarters through the cycle, where the
  // lift's key is the step height), found by bisection on the step's time.
  auto smoothed_apex = [&](int step, int s) {
    double lo = contact_time[size_t(step)], hi = contact_time[size_t(step + 1)];
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      GaitAt g;
      gait_at(mid, &g, &tap_params, &tap_curves);
      const double own = s == 0 ? g.phase : g.phase - 0.5;
      ((own - std::floor(own + 1e-9)) < 0.75 ? lo : hi) = mid;
    }
    double out[kSwingChannels];
    smoothed_swing(0.5 * (lo + hi), step, s, out);
    return out[1] > 0.0 ? out[1] : 1.0;
  };
  std::map<std::pair<int, int>, double> swing_apex;  // smoothed_apex by (step, foot).
  double left[2][kChannelCount] = {}, centre[kChannelCount] = {};
  double tap_left[2][kChannelCount] = {}, tap_centre[kChannelCount] = {};
  std::vector<double> reach_drop(static_cast<size_t>(frame_count), 0.0);  // How far the reach limit lowered the pelvis.

  // A foot's pose at time t of the gait `gait` (its parameters q and curves c): f->foot[s], f->toe[s]
  // and f->ankle[s], and what the frame loop needs to know of it. swing_only: a stance foot is left
  // untouched (only its footprint is returned).
  struct FootPose {
    int from = 0;            // The footprint it stands on, or swings from.
    bool swinging = false;
    double nominal_z = 0.0;  // A swing's own height curve, before the floors lift it.
  };
  auto pose_foot = [&](int s, double t, const GaitAt& gait, const ChannelCurves& curves,
                       const std::vector<double>& params, bool swing_only, FrameTargets* fp) {
    FrameTargets& f = *fp;
    const int step = gait.step;
    const double phase = gait.phase;
    const FootGeometry& g = foot[s];
    const double own = s == 0 ? phase : phase - 0.5;
    const double cycle = std::floor(own + 1e-9);
    const double frac = own - cycle;
    const int from = s == 0 ? int(2 * cycle + 1) : int(2 * cycle + 2);
    const bool swinging = frac >= 0.5 - 1e-12 && from + 2 < M;
    if (swing_only && !swinging) {
      FootPose out;
      out.from = from;
      return out;
    }
    double swing[kSwingChannels];
    swing_channels(gait, curves, params, s, swing);
    if (swinging && !tap_offset.empty()) {
      smoothed_swing(t, step, s, swing);
      // Smoothing lowers the apex, which is the step height the swing must clear: the lift is
      // scaled so that its smoothed apex is the apex again.
      auto key = std::make_pair(step, s);
      auto apex = swing_apex.find(key);
      if (apex == swing_apex.end()) apex = swing_apex.emplace(key, smoothed_apex(step, s)).first;
      swing[1] /= apex->second;
    }
    if (!tap_offset.empty()) {
      // The foot's pitch and its toes' are smoothed through lift-off too, where the stance foot rolls
      // off its toes as the step changes: between steps of different lengths the phase changes its
      // rate there, and so would the roll's. The kernel narrows only towards a landing (the one the
      // foot stands on, or the one it swings to), so the pitch a foot lands with is the procedure's.
      const double landed = swinging ? contact_time[size_t(from + 2)] - t : t - contact_time[size_t(from)];
      double through[kSwingChannels];
      smoothed_foot(t, landed, s, through);
      swing[3] = through[3];
      swing[4] = through[4];
    }
    const double progress = swinging ? std::clamp(swing[0] - cycle, 0.0, 1.0) : 0.0;
    // (Not clamped above: the scaled smoothed lift passes 1 by a hair beside its apex.)
    const double lift = swinging ? std::max(swing[1], 0.0) : 0.0;
    // The standing pose has both feet flat. The foot standing at a standing start does not strike
    // with its heel (it is already flat); a foot in its last stance before a standing end does not
    // roll onto its toes (it will not push off again).
    const bool first_stance = rest_start && !swinging && from == 1;
    const bool last_stance = rest_end && !swinging && from + 2 >= M;
    double pitch = swing[3];
    if (first_stance) pitch = std::min(pitch, 0.0);
    if (last_stance) pitch = std::max(pitch, 0.0);
    // The roll over the ball sets in over the first few degrees of toes-down pitch (the procedure's
    // onset, kRollOnsetRad): the heel starts to rise with zero speed instead of at the full roll
    // rate. Applied to the pitch itself, so the rolling foot stays rigid and its toe exact.
    // A swinging foot does not roll: where its pitch crosses zero in the air the onset would bend the
    // pitch's rate there (a toe kink of about 0.7 m/s), so it fades out as the foot lifts.
    if (foot[s].has_toe && pitch < 0.0) {
      const double onset = Smoothstep(-pitch / procedure_internal::kRollOnsetRad);
      const double rolling = swinging ? 1.0 - Smoothstep(lift / kToeFloorSoftLift) : 1.0;
      pitch *= 1.0 - rolling * (1.0 - onset);
    }
    const Footprint& base = F[size_t(from)];
    Eigen::Vector3d ankle;
    double heading = base.heading_rad;
    double ground_pitch = base.pitch_rad;  // The foot stands (and lands) pitched to the ground.
    double stands_z = base.ground_z;       // Where the foot stands, or the higher end of its swing.
    double nominal_z = 0.0;  // The swing's own height curve, before the floors.
    double along = 0.0;      // A swing's way along its route (0 in stance).
    double to_go = 0.0;      // And how far it has still to go, metres (along its chord).
    if (!swinging) {
      ankle = base.position + Eigen::Vector3d(0, 0, OverPitched(g.ankle_height, ground_pitch));
    } else {
      const SwingEnvelope& e = envelopes.at(from);
      // Stepping down, the foot reaches over the edge and then lowers: its way along the swing leads
      // the swing's progress towards landing, the more the deeper the step (up to kStepDownLegs), so
      // a foot landing past a nosing comes down over the last part of the swing's time instead of
      // in the frames after its heel clears the nosing. (Stepping up, the mirror image, a rise before
      // reaching over, made the forward motion too abrupt for every step up; only a riser right in
      // front of the toes gets a little of it, below.) A swing that steps down only from ground it
      // passes over near its landing (from the floor over a block onto lower ground beyond it) leads
      // by as much, growing from none at lift-off: its take-off may be next to the block's riser,
      // where a faster start would lift the toes over it in a few frames.
      along = progress;
      auto lead = [&](double down) { return 1.0 - std::pow(1.0 - progress, 1.0 + down); };
      const double down = std::clamp((e.za - e.zb) / (kStepDownLegs * leg), 0.0, 1.0);
      if (down > 0.0) along = lead(down);
      const double approach = std::clamp(e.landing_drop / (kStepDownLegs * leg), 0.0, 1.0);
      if (approach > down) along += Smoothstep(progress) * (lead(approach) - along);
      // With a riser right in front of its toes the foot lifts before it moves forward: its way lags its
      // progress at first, the more the higher the riser (fully at kStepDownLegs), and is its progress
      // again by landing. Moving forward at once, the toes' floor (the riser less the climbing slope)
      // lifted them the riser's height in a few frames.
      const double climb = std::clamp(e.takeoff_climb / (kStepDownLegs * leg), 0.0, 1.0);
      if (climb > 0.0)
        along += (1.0 - Smoothstep(progress)) * (std::pow(progress, 1.0 + kTakeOffLag * climb) - progress);
      to_go = (1.0 - along) * (e.b - e.a).norm();
      const Eigen::Vector2d xy = e.Ground(along) +
                                 e.outward * (swing[2] * leg);
      double end_height = g.ankle_height;
      if (e.pa != 0.0 || e.pb != 0.0) {
        ground_pitch = e.pa + along * (e.pb - e.pa);
        end_height = (1.0 - along) * OverPitched(g.ankle_height, e.pa) +
                     along * OverPitched(g.ankle_height, e.pb);
      }
      // The ground under the height curve goes from one footprint's height to the other's with zero
      // vertical speed at both ends: a foot stepping down (or up) does not start falling (rising)
      // at lift-off, nor land still moving by the rise.
      const double nominal = end_height + (1.0 - lift) * (e.za + Smoothstep(along) * (e.zb - e.za)) +
                             lift * (e.top + e.height);
      nominal_z = nominal;
      // The clearance envelope is a floor under the swing's own height curve: where one takes over
      // from the other the ankle's vertical speed would change in one frame, so the maximum is a
      // smooth one, exact at lift-off and landing and never below either.
      // The width is at most half the lift above the footprints' own heights: where the envelope lies
      // on those heights (flat ground, near the ends) the height curve is then exact, and the width
      // closes towards lift-off and landing only as fast as the foot itself lifts or lands.
      const double base = end_height + e.za + Smoothstep(along) * (e.zb - e.za);
      const double width = std::min(kSwingFloorSoftness * leg, 0.5 * std::max(nominal - base, 0.0));
      ankle = Eigen::Vector3d(xy.x(), xy.y(), SoftFloor(nominal, e.Min(along), width));
      heading = e.ha + along * e.dh;
      stands_z = std::max(e.za, e.zb);
    }
    const Eigen::Quaterniond turn =
        ground_pitch == 0.0 ? AxisAngle(heading, Z) : AxisAngle(heading, Z) * AxisAngle(ground_pitch, X);
    f.foot[s] = turn * AxisAngle(pitch, X);
    const double toe = last_stance ? 0.0 : swing[4];
    f.toe[s] = f.foot[s] * AxisAngle(toe, X);
    if (g.has_toe) {
      // Toes down: the foot rolls over its ball instead of pushing the toe into the ground. The
      // horizontal part of the roll fades out as the foot lifts, the vertical part is a floor, exact
      // in stance and softened once the foot has lifted (SoftFloor).
      if (pitch < 0.0) {
        Eigen::Vector3d shift = turn * (g.toe_offset - AxisAngle(pitch, X) * g.toe_offset);
        shift.z() = 0.0;
        ankle += (1.0 - lift) * shift;
      }
      const Eigen::Vector3d ball = ankle + f.foot[s] * g.toe_offset;
      const double top = stands_z + kGroundReachLegs * leg;
      double under = GroundHeightAt(path, walk.plan.segments, options.ground, ball.head<2>(), top);
      if (swinging && options.ground != nullptr) {
        // A swinging foot pitched toes-down carries its toes below the sole the clearance envelope
        // keeps clear: their floor rises before a riser ahead no steeper than the swing climbs, as the
        // envelope does, instead of the riser's height at its face; only over ground the toes will
        // pass (not the riser beyond the footprint they land on). Blended in as the envelope is, so
        // the toes leave and reach their footprints on the ground itself.
        const double cone = std::max(under, ClimbFloor(path, walk.plan.segments, options.ground, ball.head<2>(),
                                                       DirectionOf(heading), std::min(kToeConeLegs * leg, to_go),
                                                       kToeConeSamples, top));
        under += EndBlend(along) * (cone - under);
      }
      const double floor = under + OverPitched(g.toe_height, ground_pitch);
      const double width = kToeFloorSoftness * leg * Smoothstep(lift / kToeFloorSoftLift);
      ankle.z() += SoftFloor(ball.z(), floor, width) - ball.z();
    }
    f.ankle[s] = ankle;
    FootPose out;
    out.from = from;
    out.swinging = swinging;
    out.nominal_z = nominal_z;
    return out;
};
  // The floors lift a swinging ankle where they bind, and they bend where the ground does (an edge
  // under the toe, a block's corner, the envelope's slope), so the lift turned within a frame there. It
  // is widened and smoothed over the body smoothing's reach like the reach drop, never below what a
  // moment needs, within the swing: the reach narrows towards lift-off and landing, which stay exact.
  // On a fixed time grid (kRaiseGridHz), so that a bake at any frame rate gets the same lift.
  std::vector<double> raise_grid[2];
  std::vector<int> raise_id[2];
  if (!tap_offset.empty()) {
    const int n = int(std::ceil(total * kRaiseGridHz)) + 2;
    std::vector<double> grid_params(kParamCount);
    ChannelCurves grid_curves;
    FrameTargets scratch;
    std::vector<double> up[2];
    for (int s = 0; s < 2; ++s) {
      up[s].assign(size_t(n), 0.0);
      raise_id[s].assign(size_t(n), -1);
    }
    for (int k = 0; k < n; ++k) {
      const double tk = double(k) / kRaiseGridHz;
      GaitAt gk;
      gait_at(tk, &gk, &grid_params, &grid_curves);
      for (int s = 0; s < 2; ++s) {
        const FootPose pose = pose_foot(s, tk, gk, grid_curves, grid_params, true, &scratch);
        if (!pose.swinging) continue;
        raise_id[s][size_t(k)] = pose.from;
        up[s][size_t(k)] = scratch.ankle[s].z() - pose.nominal_z;
      }
    }
    const double sigma = options.body_smoothing_s * kRaiseGridHz;
    const int R = int(std::ceil(kSmoothingReach * sigma));
    for (int s = 0; s < 2; ++s) {
      const std::vector<int>& id = raise_id[s];
      raise_grid[s].assign(size_t(n), 0.0);
      for (int first = 0; first < n;) {
        int last = first;
        while (last + 1 < n && id[size_t(last + 1)] == id[size_t(first)]) ++last;
        if (id[size_t(first)] >= 0) SmoothUpperEnvelope(up[s], first, last, sigma, R, true, &raise_grid[s]);
        first = last + 1;
      }
    }
  }

  for (int frame = 0; frame < frame_count; ++frame) {
    // Holds repeat the first (last) walk frame; a standing end is clamped to the last contact.
    const bool holding = frame < hold_start || frame >= hold_start + walk_frames;
    double t = double(frame - hold_start) / options.fps;
    if (rest_start || rest_end) t = std::clamp(t, 0.0, total);
    GaitAt gait;
    gait_at(t, &gait, &params, &curves);
    const int step = gait.step;
    const double blend = gait.blend;
    Eigen::Vector2d middle;  // The pelvis's horizontal position.
    double heading;          // The body's.
    if (tap_offset.empty()) {
      body_channels(gait, curves, left, centre);
      middle = body_xy(gait, params, centre, &heading);
    } else {
      for (int s = 0; s < 2; ++s)
        for (int ch : kStandingArm) left[s][ch] = 0.0;
      for (int ch : kStandingCentre) centre[ch] = 0.0;
      middle.setZero();
      double turned = 0.0, own_heading = 0.0;
      bool first = true;
      for_each_tap(t, 1.0, [&](double w, const GaitAt& tg) {
        body_channels(tg, tap_curves, tap_left, tap_centre);
        for (int s = 0; s < 2; ++s)
          for (int ch : kStandingArm) left[s][ch] += w * tap_left[s][ch];
        for (int ch : kStandingCentre) centre[ch] += w * tap_centre[ch];
        double h;
        middle += w * body_xy(tg, tap_params, tap_centre, &h);
        if (first) own_heading = h;
        first = false;
        turned += w * std::remainder(h - own_heading, 2.0 * M_PI);
      });
      heading = own_heading + turned;
    }

    for (int s = 0; s < 2; ++s) {
      const FootPose pose = pose_foot(s, t, gait, curves, params, false, &f);
      const int from = pose.from;
      const bool swinging = pose.swinging;
      const FootGeometry& g = foot[s];
      const Footprint& base = F[size_t(from)];
      Eigen::Vector3d& ankle = f.ankle[s];
      if (swinging) {
        std::array<int, 2>& sf = swing_frames[size_t(from + 2)];
        if (!holding) {
          sf[0] = std::min(sf[0], frame);
          sf[1] = std::max(sf[1], frame);
        }
        if (!raise_grid[s].empty()) {
          // The floors' lift, smoothed on the fixed time grid, where both grid points about t are in
          // this swing (near its ends the grid's taper leaves the lift as it is anyway).
          const double x = t * kRaiseGridHz;
          const int g0 = std::clamp(int(std::floor(x)), 0, int(raise_grid[s].size()) - 2);
          if (x >= 0.0 && raise_id[s][size_t(g0)] == from && raise_id[s][size_t(g0 + 1)] == from) {
            const double u = std::clamp(x - g0, 0.0, 1.0);
            const double lifted = raise_grid[s][size_t(g0)] * (1.0 - u) + raise_grid[s][size_t(g0 + 1)] * u;
            ankle.z() = pose.nominal_z + std::max(ankle.z() - pose.nominal_z, lifted);
          }
        }
      }
      procedure_internal::SetArmTargets(left[s], s, &f);

      // Which joints sit exactly where this footprint planted them.
      const Eigen::Vector3d planted_ankle =
          base.position + Eigen::Vector3d(0, 0, OverPitched(g.ankle_height, base.pitch_rad));
      if ((ankle - planted_ankle).norm() < kExact)
        Extend(&walk.footprints[size_t(from)].ankle_planted, frame, &ankle_closed[size_t(from)]);
      else if (!walk.footprints[size_t(from)].ankle_planted.empty())
        ankle_closed[size_t(from)] = 1;
      if (g.has_toe) {
        const Eigen::Vector3d ball = ankle + f.foot[s] * g.toe_offset;
        if ((ball - planted_toe[size_t(from)]).norm() < kExact)
          Extend(&walk.footprints[size_t(from)].toe_planted, frame, &toe_closed[size_t(from)]);
        else if (!walk.footprints[size_t(from)].toe_planted.empty())
          toe_closed[size_t(from)] = 1;
      }
    }

    // Body: carried along the planner's trajectory (the path, corners rounded) between the two
    // footprints of the step (the pelvis lead ahead of their midpoint), at their mean ground height.
    const double ground_a = 0.5 * (F[size_t(step - 1)].ground_z + F[size_t(step)].ground_z);
    const double ground_b = 0.5 * (F[size_t(step)].ground_z + F[size_t(step + 1)].ground_z);
    const Eigen::Quaterniond turn = AxisAngle(heading, Z);
    Eigen::Quaterniond yaw_rotation;
    f.pelvis_delta = turn * procedure_internal::PelvisRotation(centre, &yaw_rotation);
    Eigen::Vector3d pelvis(middle.x(), middle.y(),
                           ground_a + (ground_b - ground_a) * blend + rig.rest_pelvis_height_m +
                               centre[kChPelvisHeight] * leg);
    // A path walk stretches its legs more than the gait's own steps (up stairs, over stepping stones,
    // long steps at a corner's exit): its reach limit is softer, so the pelvis lowers earlier and the
    // knee does not snap straight and back where a leg nears full reach.
    const double free_z = pelvis.z();
    procedure_internal::LimitPelvisReach(rig, f.pelvis_delta, f.ankle, &pelvis, kPathReachSoftness);
    reach_drop[size_t(frame)] = free_z - pelvis.z();
    f.pelvis = pelvis;
    f.pole[0] = f.pole[1] = turn * (yaw_rotation * Y);
    procedure_internal::SetTrunkTargets(rig, centre, &f);
    frame_targets[size_t(frame)] = f;
  }
  // The reach limit lowers the pelvis most where a leg nears full stretch, and there its drop turns in
  // a frame or two (the rise a leg allows falls steeply near full reach). The drop is widened to the
  // largest within the body smoothing's reach either side and then smoothed by it: never less than
  // what each frame needs, so the feet stay in reach.
  if (!tap_offset.empty()) {
    const double sigma = options.body_smoothing_s * options.fps;
    std::vector<double> drop(reach_drop.size());
    SmoothUpperEnvelope(reach_drop, 0, frame_count - 1, sigma, int(std::ceil(kSmoothingReach * sigma)), false, &drop);
    for (int k = 0; k < frame_count; ++k) frame_targets[size_t(k)].pelvis.z() += reach_drop[size_t(k)] - drop[size_t(k)];
  }
  procedure_internal::PoseSink sink;
  sink.t = m.translations.data();
  sink.r = m.rotations.data();
  sink.joint_count = size_t(rig.joint_count);
  std::vector<const FrameTargets*> planned(frame_targets.size());
  for (size_t k = 0; k < frame_targets.size(); ++k) planned[k] = &frame_targets[k];
  procedure_internal::EvaluateFrames(rig, planned.data(), nullptr, frame_count, kAllGroups, sink);

  for (int k = 2; k < M; ++k) {
    PathWalkSwing sw;
    sw.foot = F[size_t(k)].foot;
    sw.from_footprint = k - 2;
    sw.to_footprint = k;
    sw.start_frame = std::min(swing_frames[size_t(k)][0], frame_count - 1);
    sw.end_frame = walk.footprints[size_t(k)].contact_frame;
    sw.clearance_m = walk.plan.landing_step_height_m[size_t(k)];
    sw.segment = F[size_t(k)].segment;
    walk.swings.push_back(sw);
  }
  return walk;
}

}  // namespace walktune
