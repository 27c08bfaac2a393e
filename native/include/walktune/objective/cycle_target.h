#pragma once

#include <Eigen/Core>
#include <vector>

#include "walktune/gait/gait_analysis.h"
#include "walktune/skeleton/roles.h"
#include "walktune/skeleton/skeleton.h"

// The MoCap side of eq. 1: one gait cycle of a clip, cut heel strike to heel strike, resampled to the
// procedure's frame count and expressed in the walking frame the procedure's own cycle is expressed in.
//
// Walking frame. Heading: the cycle's stride (from the heel strike that starts it to the one that ends
// it) points along +Y, Z up, so the character's left is -X as in the procedure. Progression: the steady
// forward advance (one stride per cycle) is subtracted, so what remains is the motion about the
// footprints. The origin splits the two feet's footprints as the symmetric procedure would: laterally
// their midpoint; forward the mean of the cycle foot's starting footprint and the other foot's moved
// back half a stride; vertically the mean of their ground heights. The procedure puts the left
// footprint at y = 0 at phase 0 and advances 2 L per cycle, so its frame k gets
// y -= 2 L k / K and the two sides meet in the same coordinates (see WalkObjective).
//
// Phase. Target frame k has the procedure's phase k / K (phase 0 = left heel strike). A cycle of the
// right foot starts at phase 0.5, so its first half lands on target frames K/2..K-1 and its second
// half on 0..K/2-1 (a cycle is periodic, which is what makes the wrap seamless).
namespace walktune {

struct CycleTargetOptions {
  int frames_per_cycle = 60;  // K, the procedure's frame count; even, >= 8.
};

// Immutable target of one cycle.
struct CycleTarget {
  int frames_per_cycle = 0;
  int joint_count = 0;
  std::vector<Eigen::Vector3d> positions;  // [k * joint_count + joint], walking frame, metres.

  int cycle_index = 0;
  Side foot = Side::kLeft;          // Foot whose heel strikes start and end the cycle.
  int start_frame = 0;              // Clip frames of the two heel strikes.
  int end_frame = 0;
  double phase_offset = 0.0;        // Procedure phase of the cycle's first heel strike (0 or 0.5).
  double duration_s = 0.0;
  double stride_m = 0.0;            // Distance between the two heel strikes' footprints.
  double step_length_m = 0.0;       // Mean of the cycle's steps (gait analysis).
  double step_height_m = 0.0;
  double leg_length_m = 0.0;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // World point of the walking frame's origin.
  double heading_rad = 0.0;         // World yaw of the stride direction from +Y (counter-clockwise).
};

// The footprints that bound a cycle: the cycle foot's contacts at its two heel strikes and the other
// foot's last contact in between. A member is null when the gait analysis has no such contact.
struct CycleFootprints {
  const FootContact* first = nullptr;
  const FootContact* other = nullptr;
  const FootContact* last = nullptr;
  bool complete() const { return first && other && last; }
};
CycleFootprints FindCycleFootprints(const GaitAnalysis& gait, const GaitCycle& cycle);

// Builds the target of cycle `cycle_index` of `gait` from the clip's world positions
// ([frame * joint_count + joint]). Throws walktune::Error when the index is out of range, the cycle
// is degenerate (shorter than 4 frames, no forward travel) or its footprints cannot be found.
CycleTarget PrepareCycleTarget(const Skeleton& skeleton, const RoleMap& roles,
                               const std::vector<Eigen::Vector3d>& world_positions, int frame_count,
                               double fps, const GaitAnalysis& gait, int cycle_index,
                               const CycleTargetOptions& options = {});

}  // namespace walktune
