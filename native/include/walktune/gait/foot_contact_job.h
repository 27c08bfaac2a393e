#pragma once

#include <Eigen/Core>
#include <vector>

#include "walktune/gait/gait_analysis.h"

namespace walktune {

// Finds the plants of one foot from its ankle and toe tracks.
//
// Why this recipe. A foot is planted when it is slow and low.
//  - "Slow" is the ankle's horizontal speed: central differences, then a centred moving average over
//    about 40 ms, because optical MoCap jitters by millimetres per frame, which is tenths of a m/s at
//    120 fps. Runs of frames below contact_speed_mps are plant candidates. Two runs are one plant when
//    the gap between them is shorter than min_contact_seconds (the forefoot slap just after heel
//    strike) or when the toe joint stays below twice that speed through the gap (the heel rises and
//    the ankle moves while the foot rolls over its planted toe, which on the terrain blocks can last
//    a quarter of a second).
//  - "Low" cannot be a fixed height: the subject-3 terrain and the subject-143 stairs put plants
//    0.2-0.45 m apart. So the ground is the foot's own minimum: the sole height of a frame is the
//    lower of (ankle z - rest ankle height) and (toe z - rest toe height), the local ground of a
//    candidate is its lowest sole height, and only the frames around it within contact_height_m of
//    that ground belong to the plant. A foot that is slow on its way up or down a stair is cut off
//    where it leaves that level. A run in which the foot also stands still vertically (smoothed
//    vertical sole speed below contact_speed_mps for a plant's length) at two levels more than
//    contact_height_m apart is split between them: a short plant on a block followed by a step off it
//    that mostly drops (or preceded by one that mostly rises) is slow horizontally throughout, and the
//    run's lowest point would otherwise hide the plant above it.
//  - Heel strike (start_frame) is the first frame at which the foot has stopped AND is down. Down
//    means it will not come lower by more than a quarter of contact_height_m within the next 0.1 s
//    (stepping down, a foot often stops a few centimetres above the lower block and is then lowered
//    onto it). From the candidate the start is grown backwards by hysteresis on the UNSMOOTHED speed
//    (below twice contact_speed_mps, across excursions shorter than a plant): the ankle has nearly
//    stopped when the heel lands, then the foot rotates about the heel and the ankle moves forward a
//    few centimetres until the forefoot is down; smoothing would merge that slap with the end of the
//    swing and put heel strike at foot-flat, about 50 ms late.
//  - The end (end_frame, last planted frame) grows forwards while the smoothed speed stays below twice
//    contact_speed_mps and the foot is low. Plants that end up closer than a plant's length are one
//    plant; plants shorter than min_contact_seconds are noise.
// Checked against hand-labelled heel strikes of three clips (tests/data/gait/).
struct FootContactJob {
  // Job input.
  const Eigen::Vector3d* positions = nullptr;  // [frame * joint_count + joint], metres, Z up.
  int joint_count = 0;
  int frame_count = 0;   // Frames in `positions`.
  int first_frame = 0;   // Frames before it are ignored.
  double fps = 0.0;
  int ankle = -1;        // Joint indices of this foot.
  int toe = -1;          // May be -1: then the ankle alone says how low the foot is.
  double rest_ankle_height_m = 0.0;  // RestAnkleHeight().
  double rest_toe_height_m = 0.0;    // Toe joint above the sole in the rest pose.
  Side foot = Side::kLeft;
  GaitOptions options;
  // Job output: appended, by start frame.
  std::vector<FootContact>* out_contacts = nullptr;

  // Validates job parameters.
  bool Validate() const;
  // Runs the job; returns false (and does nothing) when Validate() fails.
  bool Run() const;
};

}  // namespace walktune
