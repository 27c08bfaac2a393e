#pragma once

#include <Eigen/Core>
#include <vector>

#include "walktune/bvh/raw_clip.h"
#include "walktune/skeleton/clip_import.h"
#include "walktune/skeleton/roles.h"

namespace walktune::detail {

// A raw clip posed in its own units and axes (scale 1, no axis conversion), with its roles, for the
// detections that must not assume either. Long clips are posed on a sample of their frames; a clip
// without frames is posed once at its rest.
struct FileSpaceClip {
  ImportedClip clip;
  RoleMap roles;
  int posed_frames = 0;                   // Frames in `positions` (>= 1), at most 1000 spread over the clip.
  std::vector<Eigen::Vector3d> positions;  // [frame * joint_count + joint] world joint positions.
  std::vector<Eigen::Vector3d> foot_tips;  // [frame * 2 + side] toe (or ankle) end site, if any.

  const Eigen::Vector3d& position(int frame, int joint) const {
    return positions[size_t(frame) * size_t(clip.skeleton.joint_count()) + size_t(joint)];
  }
};

// Throws walktune::Error on an invalid clip, as ImportClip does.
FileSpaceClip PoseInFileSpace(const bvh::RawClip& clip);

UpAxisDetection DetectUpAxis(const FileSpaceClip& posed);
UnitDetection DetectUnits(const FileSpaceClip& posed, const Eigen::Vector3d& up);

}  // namespace walktune::detail
