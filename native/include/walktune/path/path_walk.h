#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "walktune/path/footstep_planner.h"
#include "walktune/path/path_polyline.h"
#include "walktune/procedure/walk_procedure.h"
#include "walktune/skeleton/skeleton.h"

// The walk along a path (docs/walk.md): footsteps from the planner, parameters per step from the gait
// library, the procedure run step by step with the parameters blended across step boundaries, the body
// carried along the path and every stance foot exactly on its footprint.
namespace walktune {

class GaitLibraryIndex;

// The body smoothing's default and largest value (PathWalkOptions::body_smoothing_s), seconds.
constexpr double kDefaultBodySmoothingSeconds = 0.05;
constexpr double kMaxBodySmoothingSeconds = 0.2;

struct PathWalkOptions {
  double fps = 30.0;
  // Duration of one step (contact to the next opposite contact), seconds; 0 = the cadence model
  // (StepSeconds).
  double step_seconds = 0.0;
  bool clamp = false;  // Clamp infeasible segments with a warning instead of failing.
  StepLimits limits;
  // Standing ends start from (and stop in) the gait's standing pose: both feet side by side, the
  // pelvis over their midpoint, every joint at rest. Mid-stride ends cut the walk out of a steady gait.
  WalkEnd start = WalkEnd::kStanding, end = WalkEnd::kStanding;
  // Frames of the standing pose before the walk's first frame and after its last (standing ends only),
  // each at most kMaxHoldFrames.
  int hold_start_frames = 0, hold_end_frames = 0;
  // Standard deviation, in seconds, of the Gaussian the body's channels (pelvis, trunk, head, arms)
  // are smoothed with over time; 0 takes them as the procedure gives them. The feet are not smoothed:
  // their planted frames stay exact.
  double body_smoothing_s = kDefaultBodySmoothingSeconds;
  std::string source = "path walk";
  // The ground from the scene (not owned; null: the path's height plus the segments' rise). With it the
  // footprints are cast onto it, and each swing clears the highest geometry under the swept sole by
  // kGroundClearanceLegs leg lengths (a segment's step height is then a minimum).
  const GroundSurface* ground = nullptr;
};

// The longest hold of the standing pose at either end of a walk, frames (an hour at 30 fps is 108000:
// anything longer is a typo, not a hold).
constexpr int kMaxHoldFrames = 100000;

// Clearance of the swing sole over the highest ground under its path at the swing's apex, when the
// ground comes from the scene, in leg lengths (so it scales with the rig): 5 cm for a 0.85 m leg.
constexpr double kGroundClearanceLegs = 0.06;

// Cadence model: a step of a leg-length-0.85 m walker takes 0.55 s (about 110 steps a minute), scaled
// by sqrt(leg length) for other sizes (dynamic similarity: equal Froude number), and slowed down for
// high steps and for climbing or descending.
double StepSeconds(double leg_length_m, double step_height_m, double rise_m);

// Inclusive range of walk frames; empty when first > last.
struct FrameRange {
  int first = 0;
  int last = -1;
  bool empty() const { return first > last; }
};

struct PathWalkFootprint {
  Footprint footprint;
  Eigen::Vector3d toe_position = Eigen::Vector3d::Zero();  // Ground point under the planted toe joint.
  double contact_seconds = 0.0;  // Heel strike time (negative for the foot standing before the start).
  int contact_frame = 0;         // First frame at or after the contact (clamped to the walk).
  FrameRange ankle_planted;      // Frames with the ankle exactly on the footprint.
  FrameRange toe_planted;        // Frames with the toe joint exactly on its planted point.
};

struct PathWalkSwing {
  int foot = 0;
  int from_footprint = 0, to_footprint = 0;
  int start_frame = 0, end_frame = 0;  // Lift-off and landing frames.
  double clearance_m = 0.0;            // Asked-for apex of the ankle above the higher footprint.
  int segment = 0;                     // Segment of the landing footprint.
};

// Where a step lies against the gait library's walks (the hull of its sites over step length and step
// height). Outside, the library answers at the nearest point of its hull; the side is the axis along
// which the step is farther from that point, in the library's normalised units (so a step just under
// the hull's sloping lower edge is lower, not shorter).
enum class LibrarySide { kInside, kLonger, kHigher, kShorter, kLower };

const char* LibrarySideName(LibrarySide side);  // "inside", "longer", "higher", "shorter", "lower".

struct PathWalkStep {
  int from_footprint = 0;            // Step from this contact to the next one.
  double step_length_m = 0.0, step_height_m = 0.0, rise_m = 0.0, seconds = 0.0;
  LibrarySide library_side = LibrarySide::kInside;
  // Shorter than the full steps of its segments: a step into or out of standing, or a turning step.
  bool shortened = false;
  bool outside_library() const { return library_side != LibrarySide::kInside; }
};

struct PathWalk {
  Motion motion;                     // On the rig's skeleton, in the path's space.
  FootstepPlan plan;
  std::vector<PathWalkFootprint> footprints;  // Same order as plan.footprints.
  std::vector<PathWalkSwing> swings;
  std::vector<PathWalkStep> steps;
  std::vector<std::string> warnings;  // The planner's, then the synthesis'.
  double ankle_height_m[2] = {0, 0};  // Planted ankle joint above the ground, per side.
  double toe_height_m[2] = {0, 0};    // Planted toe joint above the ground, per side.
};

// Step widths per segment from the library (or the defaults), then the plan. Used alone to preview
// footprints before baking.
FootstepPlan PlanPathFootsteps(const WalkRig& rig, const PathPolyline& path, const std::vector<StepSegment>& segments,
                               const GaitLibraryIndex* library, const PathWalkOptions& options);

// Ground point under the toe joint of each footprint of a plan, while that foot stands flat on it.
std::vector<Eigen::Vector3d> PlannedToePositions(const WalkRig& rig, const FootstepPlan& plan);

// The whole walk. `library` may be null: every step then uses the default parameters (with its own
// step length and height). Throws walktune::Error for invalid requests (see PlanFootsteps), a library
// whose dimension is not the parameter count, or a walk too long to hold.
PathWalk SynthesizePathWalk(const WalkRig& rig, const PathPolyline& path, const std::vector<StepSegment>& segments,
                            const GaitLibraryIndex* library, const PathWalkOptions& options);

}  // namespace walktune
