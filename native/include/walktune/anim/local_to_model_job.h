#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "walktune/skeleton/skeleton.h"

namespace walktune {

// Forward kinematics for one frame: local joint transforms -> model-space (world) joint transforms.
// Walks the flat parents array once.
struct LocalToModelJob {
  // Job input.
  const Skeleton* skeleton = nullptr;
  const Eigen::Vector3d* translations = nullptr;   // joint_count local translations.
  const Eigen::Quaterniond* rotations = nullptr;   // joint_count pose rotations.
  // Job output (rotations optional).
  Eigen::Vector3d* out_positions = nullptr;        // joint_count world positions.
  Eigen::Quaterniond* out_rotations = nullptr;     // joint_count world orientations, may be null.

  // Validates job parameters.
  bool Validate() const;
  // Runs the job; returns false (and does nothing) when Validate() fails.
  bool Run() const;
};

// World positions of every joint on every frame: [frame * joint_count + joint].
std::vector<Eigen::Vector3d> ComputeModelPositions(const Skeleton& skeleton, const Motion& motion);

// World positions of frames [first_frame, first_frame + frame_count) into out_positions
// ([(frame - first_frame) * joint_count + joint]), allocating nothing per frame. Frames are
// independent, so threads may each take a range. Throws walktune::Error on inconsistent input.
void ComputeModelPositions(const Skeleton& skeleton, const Motion& motion, int first_frame,
                           int frame_count, Eigen::Vector3d* out_positions);

// World positions of the end sites of joints that have one, on one frame, given the world transforms.
// (Used for drawing and for toe tips.)
Eigen::Vector3d EndSitePosition(const Skeleton& skeleton, int joint, const Eigen::Vector3d& world_pos,
                                const Eigen::Quaterniond& world_rot);

}  // namespace walktune
