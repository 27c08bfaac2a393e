#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "walktune/skeleton/clip_import.h"
#include "walktune/skeleton/roles.h"
#include "walktune/skeleton/skeleton.h"

// The canonical standing pose: one layer between a file's or rig's own joint frames and everything
// that reads rest geometry (procedure, objective, gait analysis), the way a retargeter works.
//
// For every joint j a standing world rotation S_j is computed from the clip's frames. The standing
// skeleton has identity rest rotations and offsets t'_c = S_parent(c) t_c (end sites S_j e_j), so its
// rest pose is the figure standing, legs straight, arms hanging, facing +Y. Motion is re-expressed
// exactly: local rotations q'_j = S_p (rest_j pose_j) S_j^-1 (world rotations W'_j = W_j S_j^-1),
// translations t'_j = S_p t_j; world positions are unchanged.
//
// S_j = G_j W_j(t_j), where t_j is a reference frame and G_j a world rotation, both chosen from
// world positions only, or a mean over frames of such products. A clip whose joint frames are
// re-expressed (W''_j = W_j R_j, any R_j) therefore gets S''_j = S_j R_j and the very same standing
// skeleton and motion: the result does not depend on the file's rest pose, channel layout or bone
// axes. Per role (Y_t is the heading yaw at frame t that turns the hips' left, right hip to left hip,
// to -X, i.e. forward to +Y):
//   pelvis, spine,  the mean over the frames of Y_t W_j(t): the trunk's own posture as it walks,
//   neck, head,     heading removed (a level or straightened trunk would put a bias the walk's
//   clavicle        parameters cannot take out, several centimetres at the shoulders);
//   thigh, shin     Y_t then the minimal swing to -Z, at the leg's mid-stance (the frame where the
//                   hip-to-ankle line is longest and most vertical);
//   ankle, toe      Y_t at that leg's mid-stance: the planted foot as it stood;
//   upper arm,      Y_t then the minimal swing to -Z, at the frame where the bone hangs the most;
//   forearm, hand
//   anything else   carried rigidly with its nearest mapped ancestor (its G and t; the trunk's t is
//                   the frame where the pelvis stands most upright); joints above the pelvis (a
//                   static placeholder root) keep their own frame, S_j = W_j at that frame, so a
//                   placeholder that never moves is written back unmoved.
// A reference frame close to the standing pose keeps each swing small, so every bone keeps its own
// twist. A clip without frames (a rig) uses its rest pose as its only frame.
namespace walktune {

// S_j of every joint from the clip's frames (or its rest pose when motion has no frames). Roles may
// be incomplete: joints the rule cannot place are carried with their parent, or keep their frame.
// Throws walktune::Error on inconsistent sizes.
std::vector<Eigen::Quaterniond> ComputeStandingRotations(const Skeleton& skeleton, const Motion& motion,
                                                         const RoleMap& roles);

// The standing skeleton: identity rest rotations, offsets and end sites in standing world axes.
Skeleton StandingSkeleton(const Skeleton& skeleton, const std::vector<Eigen::Quaterniond>& standing);

// Motion on `skeleton` re-expressed on its standing skeleton, and back. Both are exact (to rounding)
// and inverse to each other; translations of every joint are converted, not only position channels.
Motion ToStandingMotion(const Skeleton& skeleton, const Motion& motion,
                        const std::vector<Eigen::Quaterniond>& standing);
Motion FromStandingMotion(const Skeleton& skeleton, const Motion& standing_motion,
                          const std::vector<Eigen::Quaterniond>& standing);

// The standing pose as world rotations from each joint's rest world frame, D_j = S_j W_j(rest)^-1.
// Unlike S these do not depend on the axes a joint's frame has in that rest pose (a BVH joint's or
// the Blender bone's built on it), so a rig stores them and gets S back on its own bone frames with
// StandingFromOffsets.
std::vector<Eigen::Quaterniond> StandingOffsets(const Skeleton& skeleton,
                                                const std::vector<Eigen::Quaterniond>& standing);
std::vector<Eigen::Quaterniond> StandingFromOffsets(const Skeleton& skeleton,
                                                    const std::vector<Eigen::Quaterniond>& offsets);

// The clip's standing rotations: clip.standing when it carries them (checked against the skeleton),
// else computed from its frames and `roles`. Throws walktune::Error naming the clip.
std::vector<Eigen::Quaterniond> StandingRotationsOf(const ImportedClip& clip, const RoleMap& roles);

}  // namespace walktune
