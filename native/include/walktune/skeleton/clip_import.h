#pragma once

#include <Eigen/Core>
#include <string>

#include "walktune/bvh/raw_clip.h"
#include "walktune/skeleton/skeleton.h"

namespace walktune {

// How file units and axes map into the core's metres, Z up.
struct ImportOptions {
  double unit_scale = 0.0;       // Metres per file unit; 0 = detect from the skeleton's size.
  std::string axis_forward = "-Z";  // File axis that points forward (Blender's BVH importer default).
  std::string axis_up = "Y";        // File axis that points up.
};

// Known unit scales, metres per file unit.
constexpr double kCmuUnitMetres = 0.056444;  // CMU cgspeed: 1 unit = 1/0.45 inch.
constexpr double kCentimetreMetres = 0.01;
constexpr double kInchMetres = 0.0254;

// Rotation taking file axes to the core's (forward -> +Y, up -> +Z), as Blender's axis_conversion.
// Throws walktune::Error for an invalid pair (e.g. forward == up). Axis names: X Y Z -X -Y -Z.
Eigen::Matrix3d AxisConversion(const std::string& axis_forward, const std::string& axis_up);

// Detects metres per file unit from the rest skeleton's height along the up axis (a standing human is
// 1.2-2.2 m): CMU units, centimetres, inches, millimetres or metres. Returns 0 when nothing fits.
// The height spans rest joint positions and end sites. In 1.2-2.2 m the candidates cannot be confused;
// failing that, a 0.6-3 m pass takes CMU units when cgspeed's joint names (LHipJoint, LowerBack) are
// present, else the unit giving the height nearest 1.7 m. Throws walktune::Error for a bad axis name.
double DetectUnitScale(const bvh::RawClip& clip, const std::string& axis_up = "Y");

// A clip in the core's conventions, with what is needed to write it back in the file's own.
struct ImportedClip {
  Skeleton skeleton;
  Motion motion;
  double unit_scale = 1.0;                 // Metres per file unit actually used.
  bool unit_detected = false;
  Eigen::Matrix3d axis_conversion = Eigen::Matrix3d::Identity();  // File -> core.
  std::string source;
  // Standing world rotation per joint (walktune/skeleton/standing_pose.h); empty until known, then
  // computed from the frames. A walk made on a clip carries its source's, a rig the one it stores.
  std::vector<Eigen::Quaterniond> standing;
};

// Builds the skeleton and motion from a raw clip. Throws walktune::Error on invalid raw data
// (e.g. no joints, values of the wrong count) or when the unit cannot be detected and none is given.
ImportedClip ImportClip(const bvh::RawClip& clip, const ImportOptions& options = {});

// Turns a motion on `skeleton` back into a raw clip in the template's units, axes and channel layout
// (joint names, hierarchy and CHANNELS of `layout`), so it can be written as BVH.
bvh::RawClip ExportClip(const Skeleton& skeleton, const Motion& motion, const bvh::RawClip& layout,
                        double unit_scale, const Eigen::Matrix3d& axis_conversion);

}  // namespace walktune
