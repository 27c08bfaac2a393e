#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "walktune/path/body_trajectory.h"
#include "walktune/path/ground_surface.h"
#include "walktune/path/path_polyline.h"

// Footstep planning along a path (the paper's Fig. 3): segments by arc length ask for a step length,
// a step height and a ground rise; the planner fits a whole number of steps into each segment and lays
// alternating left/right footprints beside the path, or rather beside the body's trajectory: the path
// with its corners rounded so that no step turns the feet by more than a limit (BodyTrajectory).
namespace walktune {

// One segment of the request. It runs from start_m to the next segment's start (the last one to the
// end of the path).
struct StepSegment {
  double start_m = 0.0;
  double step_length_m = 0.7;
  double step_height_m = 0.08;  // Swing ankle apex above its planted height over the higher footprint.
  double rise_m = 0.0;          // Ground of the segment above the path's own height (a stair, a block).
};

// Limits of what a walk can do, in leg lengths (hip-knee + knee-ankle), so they scale with the rig.
struct StepLimits {
  double min_step_length = 0.25;   // The procedure's step_length bounds.
  double max_step_length = 1.2;    // Beyond this the stance leg cannot reach the next footprint.
  double max_step_height = 0.5;    // The procedure's step_height upper bound.
  double max_rise_per_step = 0.3;  // Ground height change between successive footprints.
  // Largest change of foot heading from one footprint to the next (left to right), degrees; people
  // turn by about 30-45 degrees a step at walking pace. Valid range kMinTurnPerStepDeg..kMaxTurnPerStepDeg.
  double max_turn_per_step_deg = 40.0;
};

// Range of StepLimits::max_turn_per_step_deg: below it a corner takes a crowd of steps, above it the
// feet of a turning step cross.
constexpr double kMinTurnPerStepDeg = 10.0;
constexpr double kMaxTurnPerStepDeg = 90.0;

// The sole of a foot standing on a footprint, in the footprint's frame: from heel_m behind the ankle to
// front_m ahead of it (beyond the toes), half_width_m to each side. All zero: the footprint is a point.
struct SoleRectangle {
  double heel_m = 0.0, front_m = 0.0, half_width_m = 0.0;
};

// How a walk begins or ends. kStanding: both feet side by side on the path's end, reached through
// shorter steps (half, then three quarters of the segment's step). kMidStride: the walk is cut out of a
// steady gait (one foot in late stance), for loops and cuts.
enum class WalkEnd { kStanding, kMidStride };

struct FootstepRequest {
  std::vector<StepSegment> segments;
  WalkEnd start = WalkEnd::kStanding, end = WalkEnd::kStanding;
  double leg_length_m = 0.0;
  // Lateral distance between the left and right footprints, per segment (empty: one value for all,
  // step_width_m).
  double step_width_m = 0.0;
  std::vector<double> segment_step_widths_m;
  StepLimits limits;
  // How far the middle of the sole is ahead of the ankle. Footprints are laid out so that the sole,
  // not the ankle, is centred where the steps fall (a stair tread holds the whole foot).
  double sole_center_offset_m = 0.0;
  // Soles of the left and right foot: a footprint whose sole would overlap the previous one's, or
  // reach past its line on the inside of a turn, is moved outward until it does not; on a ground
  // from the scene, the whole sole rests on the surface.
  SoleRectangle sole[2];
  // false: an infeasible segment is an error naming it. true: its values are clamped into the limits
  // and a warning says so.
  bool clamp = false;
  std::string source = "segments";  // Names the input in messages.
  // The ground from the scene (not owned; null: the path's height plus the segment's rise). With it,
  // every footprint is cast onto the surface under its sole and the segments' rise is not used.
  const GroundSurface* ground = nullptr;
};

struct Footprint {
  int foot = 0;               // 0 left, 1 right.
  int segment = 0;            // Segment the footprint lies in (the first one for the step before the path).
  double arc_m = 0.0;         // Arc length of its projection on the path (negative before the start).
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // Ground point under the ankle.
  double heading_rad = 0.0;
  double ground_z = 0.0;      // position.z(): the path's height plus the segment's rise, or the ground's.
  double pitch_rad = 0.0;     // The ground's slope along the heading (toes up > 0); 0 without a ground.
  double trajectory_m = 0.0;  // Walking distance along the body's trajectory (arc_m on straight paths).
  bool turning = false;       // A turning step: in a corner too tight for the step length, shortened.
  double widened_m = 0.0;     // How far it was moved outward to keep the soles apart.
  double slid_m = 0.0;        // How far it slid along its heading to keep its sole off an edge (ground).
};

struct SegmentPlan {
  int index = 0;
  double start_m = 0.0, end_m = 0.0;
  double requested_step_length_m = 0.0;
  double step_length_m = 0.0;  // What fits a whole number of steps (the full ones, next to a standing end).
  int step_count = 0;          // Footprints laid in the segment (a standing pair counts once).
  double stretch = 1.0;        // step_length_m / requested_step_length_m.
  double step_height_m = 0.0;
  double rise_m = 0.0;
  double step_width_m = 0.0;
  int turning_steps = 0;       // Footprints of the segment that are turning steps.
  bool clamped = false;
};

struct FootstepPlan {
  // Footprint 0 is the trailing (right) foot before the path's start; footprint 1 (left) is the first
  // one on the path; they alternate from there. The walk runs from the contact of footprint 1 to the
  // contact of the last one. A standing start puts footprints 0 and 1 side by side at the path's start;
  // a standing end puts the last two side by side at its end (the trailing foot closes beside the
  // leading one).
  std::vector<Footprint> footprints;
  WalkEnd start = WalkEnd::kMidStride, end = WalkEnd::kMidStride;
  std::vector<SegmentPlan> segments;
  std::vector<std::string> warnings;
  // Requested swing clearance of the swing that lands on footprint k (k >= 2): the larger step height
  // of the segments of the footprint it passes and the one it lands on.
  std::vector<double> landing_step_height_m;
  // The path with its corners rounded: the footprints lie beside it and the body walks it.
  BodyTrajectory trajectory;
  double max_turn_per_step_deg = 40.0;
  int turning_steps = 0;    // Turning steps (short step-turns, or spin-turns on the spot) in all.
  int widened_steps = 0;    // Footprints moved outward to keep the soles apart.
  SoleRectangle sole[2];
};

// Ground height under arc length s: the path's height there plus the rise of the segment holding s
// (segment 0 before the start, the last one after the end).
double GroundHeight(const PathPolyline& path, const std::vector<SegmentPlan>& segments, double s);
// A ground from the scene is looked for at most this many leg lengths above where the foot stands (or
// last stood): what is higher is overhead (a ceiling, a lintel, a bridge over the path) and ignored.
constexpr double kGroundReachLegs = 1.0;
// Steepest a swing foot climbs, metres up per metre forward. Its clearance envelope rises no faster in
// front of a riser, so the foot starts lifting well before it (steeper, it would lift at the speed it
// moves forward in mid-swing, a visible pop); the planner keeps the ground ahead of a planted foot's
// toes under this slope where it can, so the foot need not lift a riser's height before moving on.
constexpr double kSwingClimbSlope = 1.2;

// The one ground height of the path module under a point of the ground plane. Without a surface it is
// GroundHeight at the point's projection on the path; with one, the surface's highest point there at or
// below `top` (the path's own height where the surface has none). `normal` (optional) gets the
// surface's normal (+Z without a surface).
double GroundHeightAt(const PathPolyline& path, const std::vector<SegmentPlan>& segments, const GroundSurface* ground,
                      const Eigen::Vector2d& xy, double top = std::numeric_limits<double>::infinity(),
                      Eigen::Vector3d* normal = nullptr);
// How high the ground ahead of `from` (along the unit `dir`, at `samples` points spread evenly up to
// `reach` metres) rises above what a swing climbs to there at kSwingClimbSlope: the floor a foot
// leaving `from` must rise to so that it climbs no steeper than the swing does. `top` as for
// GroundHeightAt.
double ClimbFloor(const PathPolyline& path, const std::vector<SegmentPlan>& segments, const GroundSurface* ground,
                  const Eigen::Vector2d& from, const Eigen::Vector2d& dir, double reach, int samples, double top);
// Index of the segment holding arc length s.
int SegmentAt(const std::vector<SegmentPlan>& segments, double s);

// Plans the footprints. Throws walktune::Error naming the segment (source, index, field) when the
// request is invalid (no segments, first start not 0, starts not increasing or past the path's end,
// values not finite, the turn limit out of its range) or infeasible without clamping.
FootstepPlan PlanFootsteps(const PathPolyline& path, const FootstepRequest& request);

}  // namespace walktune
