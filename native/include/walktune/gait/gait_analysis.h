#pragma once

#include <Eigen/Core>
#include <vector>

#include "walktune/skeleton/roles.h"
#include "walktune/skeleton/skeleton.h"

namespace walktune {

struct GaitOptions {
  // First frame to analyse; -1 = detect (skips the synthetic T-pose frame of cgspeed files and empty
  // all-zero frames after it).
  int first_frame = -1;
  double contact_speed_mps = 0.25;   // A foot is planted when its horizontal speed is below this...
  double contact_height_m = 0.06;    // ...and it is within this of the local ground level.
  double min_contact_seconds = 0.06; // Shorter plants are noise.
};

// One plant of one foot: the frames it is on the ground and the ground point under its ankle.
struct FootContact {
  Side foot = Side::kLeft;
  int start_frame = 0;   // Heel strike.
  int end_frame = 0;     // Last planted frame (toe off is end_frame + 1).
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // Ground point under the ankle (z = ground).
};

// A step ends with the contact of `foot`; it measures from the previous contact of the other foot.
struct Step {
  Side foot = Side::kLeft;
  int contact_frame = 0;   // Heel strike of `foot` that ends this step.
  double step_length_m = 0.0;  // Distance between the two contacts along the walking direction.
  double step_height_m = 0.0;  // Ankle lift at the swing apex above the ankle height at the contact
                               // this foot left (swing-foot clearance above the ground it left).
  double rise_m = 0.0;         // Ground height change between the previous and this contact of `foot`.
};

// Heel strike to the next heel strike of the same foot.
struct GaitCycle {
  Side foot = Side::kLeft;
  int start_frame = 0;
  int end_frame = 0;
};

struct GaitAnalysis {
  int first_frame = 0;                      // First frame analysed.
  std::vector<FootContact> contacts;        // Both feet, by start frame.
  std::vector<Step> steps;                  // By contact frame.
  std::vector<GaitCycle> cycles;            // By start frame.
  Eigen::Vector3d direction = Eigen::Vector3d::UnitY();  // Mean horizontal walking direction (unit).
  double speed_mps = 0.0;                   // Mean horizontal pelvis speed over the analysed frames.
  double leg_length_m = 0.0;                // Hip-knee + knee-ankle of the rest skeleton (mean of sides).
};

// Analyses the gait of a clip from world joint positions ([frame * joint_count + joint], metres, Z up).
// Throws walktune::Error when the role map lacks the leg roles.
GaitAnalysis AnalyzeGait(const Skeleton& skeleton, const RoleMap& roles,
                         const std::vector<Eigen::Vector3d>& positions, int frame_count, double fps,
                         const GaitOptions& options = {});

// Detects the first real motion frame: skips a leading T-pose frame (cgspeed) and all-zero frames.
int DetectFirstMotionFrame(const Skeleton& skeleton, const Motion& motion);

// Rest leg length (hip to knee plus knee to ankle, mean of both sides), metres.
double LegLength(const Skeleton& skeleton, const RoleMap& roles);

// --- Added by the gait analysis (the contract the walk procedure reproduces) ---------------------
//
// How plants (FootContact start/end) are found is explained in walktune/gait/foot_contact_job.h.
// Steps are formed in contact order (contacts sorted by start_frame, the left foot first on ties).
// A gait cycle needs exactly one contact of the other foot starting strictly after its start and
// before its end.
//
// Measures, exactly as AnalyzeGait computes them (S = the analysed frames, a(t) the ankle of a foot):
//   rest_ankle_height  = RestAnkleHeight(): in the rest pose, ankle z minus the lowest z among the
//                        ankle, the toe joint and the toe's end site (when the toe has one).
//   contact.position.x, .y = median over the contact's frames [start_frame, end_frame] of a(t).x, .y
//                        (each coordinate on its own; the mean of the two middle values for an even
//                        count).
//   contact.position.z = median over the same frames of a(t).z, minus rest_ankle_height: the ground
//                        under the ankle. So the stance ankle height is position.z + rest_ankle_height.
//   step_length_m      = dot(position(this) - position(previous contact of the other foot), u),
//                        signed, with u = WalkDirectionAround(positions, joints, pelvis,
//                        other.start_frame, this.end_frame, analysis.direction): the local travel
//                        direction. "Previous contact of the other foot" is its latest contact that
//                        starts strictly before this one.
//   step_height_m      = max of a(t).z over the swing frames (previous.end_frame, this.start_frame),
//                        both exclusive, minus (previous.position.z + rest_ankle_height), where
//                        previous is this foot's previous contact: the clearance of the ankle above
//                        its own stance height on the ground it left. 0 when the swing has no frame.
//   rise_m             = position.z(this) - position.z(previous contact of the same foot).
// A step needs a previous contact of BOTH feet: without the other foot's there is no length, without
// its own there is no swing to measure a height over (the first plant of each foot in a clip).
//   direction          = horizontal pelvis displacement from the first analysed frame to the last,
//                        normalised (+Y when it is zero).
//   speed_mps          = horizontal pelvis path length over the analysed frames / their duration.

// Rest ankle height above the lowest point of the foot, metres (see the formulas above).
double RestAnkleHeight(const Skeleton& skeleton, const LimbRoles& limb);

// Local walking direction around a step, unit, horizontal (z = 0): the pelvis's horizontal
// displacement from frame `from_frame` (start of the other foot's previous contact) to frame
// `to_frame` (end of this contact). When the pelvis moved less than 1 cm (standing), falls back to
// `fallback` (made horizontal and unit), and to +Y when that is degenerate too.
Eigen::Vector3d WalkDirectionAround(const std::vector<Eigen::Vector3d>& positions, int joint_count,
                                    int pelvis, int from_frame, int to_frame,
                                    const Eigen::Vector3d& fallback);

// First motion frame from world positions alone ([frame * joint_count + joint]), for callers that
// have no Motion: skips leading frames whose pose jumps abruptly to the next frame (the synthetic
// T-pose, empty frames at the origin). AnalyzeGait uses it when options.first_frame is -1.
int DetectFirstMotionFrame(const std::vector<Eigen::Vector3d>& positions, int joint_count,
                           int frame_count, double fps);

}  // namespace walktune
