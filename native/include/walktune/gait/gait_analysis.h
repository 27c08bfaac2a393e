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

}  // namespace walktune
