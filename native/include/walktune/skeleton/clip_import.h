#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "walktune/bvh/raw_clip.h"
#include "walktune/skeleton/skeleton.h"

namespace walktune {

// How file units and axes map into the core's metres, Z up. An empty axis or a zero scale is
// detected from the clip (DetectUpAxis, DetectUnits); a given value always wins.
struct ImportOptions {
  double unit_scale = 0.0;    // Metres per file unit; 0 = detect from the skeleton and the motion.
  std::string axis_forward;   // File axis that points forward; empty = DefaultForwardAxis(up).
  std::string axis_up;        // File axis that points up; empty = detect from the motion.
};

// Known unit scales, metres per file unit.
constexpr double kCmuUnitMetres = 0.056444;  // CMU cgspeed: 1 unit = 1/0.45 inch.
constexpr double kCentimetreMetres = 0.01;
constexpr double kInchMetres = 0.0254;

// Rotation taking file axes to the core's (forward -> +Y, up -> +Z), as Blender's axis_conversion.
// Throws walktune::Error for an invalid pair (e.g. forward == up). Axis names: X Y Z -X -Y -Z.
Eigen::Matrix3d AxisConversion(const std::string& axis_forward, const std::string& axis_up);

// The up axis of a file, from the motion: the mean direction, over frames, from the lowest foot point
// to the head (the pelvis when no head is mapped), in file axes. `rule` says how it was found:
// "motion" (detected), "given", or "default" (no head/pelvis and feet roles, or the direction is
// ambiguous; then `warnings` says so and Y, the BVH convention, is used).
struct UpAxisDetection {
  std::string axis;              // "X" ... "-Z".
  std::string rule;
  double agreement = 0.0;        // |mean unit direction| along `axis` (1 = every frame upright).
  std::vector<std::string> warnings;
};
UpAxisDetection DetectUpAxis(const bvh::RawClip& clip);

// File axis taken as forward when none is given: Blender's BVH default -Z for a Y-up file, and for
// another up axis the one that keeps the conversion a rotation about X from there (Z up -> Y, as in
// Blender's own files). Throws walktune::Error for a bad axis name.
std::string DefaultForwardAxis(const std::string& axis_up);

// Metres per file unit and the evidence behind it, all rotation-invariant so that a folded rest pose
// (every bone along its parent's +X) measures like a standing one. Lengths are in file units, 0 where
// not measured. Rules, in order of trust:
//   "leg"    thigh + shin along the hip-knee-ankle roles (OFFSETs, or the position channels that
//            restate them), mean of both legs;
//   "pelvis" median over frames of the pelvis height above the lowest foot point along `axis_up`
//            (forward kinematics with the file's rotations);
//   "span"   the longest path through the hierarchy between two leaves (end sites included): a
//            person's height or arm span; needs no roles.
// The first rule whose length fits a human in one of the candidate units (CMU 0.056444 m, cm, inch,
// mm, m) chooses; every other measured rule is checked against it and a disagreement is a warning
// naming both. metres_per_unit is 0 when no rule fits. axis_up empty = DetectUpAxis.
struct UnitDetection {
  double metres_per_unit = 0.0;
  std::string rule;                 // "leg", "pelvis", "span", or "" when nothing fits.
  double leg_length_units = 0.0;
  double pelvis_height_units = 0.0;
  double span_units = 0.0;
  std::vector<std::string> warnings;
};
UnitDetection DetectUnits(const bvh::RawClip& clip, const std::string& axis_up = "");

// A clip in the core's conventions, with what is needed to write it back in the file's own.
struct ImportedClip {
  Skeleton skeleton;
  Motion motion;
  double unit_scale = 1.0;                 // Metres per file unit actually used.
  bool unit_detected = false;
  UnitDetection units;                     // The evidence when detected (rule "given" otherwise).
  std::string axis_up, axis_forward;       // The file axes actually used.
  UpAxisDetection up;                      // How axis_up was chosen.
  std::vector<std::string> warnings;       // Doubts of the detection, for the user to see.
  Eigen::Matrix3d axis_conversion = Eigen::Matrix3d::Identity();  // File -> core.
  std::string source;
  // Standing world rotation per joint (walktune/skeleton/standing_pose.h); empty until known, then
  // computed from the frames. A walk made on a clip carries its source's, a rig the one it stores.
  std::vector<Eigen::Quaterniond> standing;
};

// Builds the skeleton and motion from a raw clip. Throws walktune::Error on invalid raw data
// (e.g. no joints, values of the wrong count) or when the unit cannot be detected and none is given.
// The detection's warnings are copied into `warnings`.
ImportedClip ImportClip(const bvh::RawClip& clip, const ImportOptions& options = {});

// Turns a motion on `skeleton` back into a raw clip in the template's units, axes and channel layout
// (joint names, hierarchy and CHANNELS of `layout`), so it can be written as BVH.
bvh::RawClip ExportClip(const Skeleton& skeleton, const Motion& motion, const bvh::RawClip& layout,
                        double unit_scale, const Eigen::Matrix3d& axis_conversion);

}  // namespace walktune
