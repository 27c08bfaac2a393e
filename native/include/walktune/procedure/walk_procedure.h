#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "walktune/procedure/params.h"
#include "walktune/skeleton/roles.h"
#include "walktune/skeleton/skeleton.h"

// The four-keyframe walk: parameters + a role-mapped skeleton -> local joint poses.
//
// Conventions. The walk goes along world +Y, Z up, the character's left is -X. Frame k of a walk
// sampled with K frames per cycle has phase (k mod K) / K in cycle c = k / K. With L the step length,
// the left heel strikes at phase 0 of cycle c on the footprint y = 2 L c and the right heel at phase
// 0.5 on y = (2 c + 1) L, so footprints alternate every L along +Y. Stance ankles stay exactly on their
// footprint (the gait analysis measures the ankle), legs are solved by analytic two-bone IK, and the
// pelvis is lowered smoothly wherever a planned foot would be out of reach.
//
// Rest orientation. Every driven joint is aimed in world space relative to its rest world pose, and
// the local pose rotation is solved from local = rest_rotation * pose_rotation, so rigs with any rest
// layout (T-pose, A-pose, bones along Y) get the same world motion.
namespace walktune {

namespace procedure_internal {
struct FrameTargets;  // A frame's plan (native/src/procedure/walk_frame.h).
}

// Precomputed, immutable data the procedure needs about one skeleton (ozz-style runtime data).
struct WalkRig {
  const Skeleton* skeleton = nullptr;  // Not owned; must outlive the rig.
  RoleMap roles;
  int joint_count = 0;
  double leg_length_m = 0.0;           // walktune::LegLength of the skeleton.

  // Rest pose in world space (pose rotations identity).
  std::vector<Eigen::Vector3d> rest_world_positions;
  std::vector<Eigen::Quaterniond> rest_world_rotations;
  // Yaw that turns the rest skeleton to face +Y (from its hips: forward = left x up).
  Eigen::Quaterniond facing = Eigen::Quaterniond::Identity();

  // Per side: bone lengths and the rest heights the feet are planted with.
  double thigh_m[2] = {0, 0}, shin_m[2] = {0, 0};
  double ankle_height_m[2] = {0, 0};   // Rest ankle above the rest sole (as the gait analysis says).
  double hip_lateral_m[2] = {0, 0};    // Rest hip offset from the pelvis along the facing's lateral axis.
  double rest_pelvis_height_m = 0.0;   // Rest pelvis above the mean rest sole.

  // Joints each group writes (JointGroup bit b -> group_joints[b]), for the objective's caches.
  std::vector<int> group_joints[6];
  // Every joint the procedure writes a non-rest pose to.
  std::vector<int> driven_joints;
  // Joints the pose job visits to write the groups of a JointGroup mask (the index): their joints and
  // every joint those read (ancestors, the pelvis, the arm references), in index order; every joint
  // for kAllGroups. The others would only follow their parents, unread.
  std::vector<int> visit_joints[kAllGroups + 1];

  // Per-joint layout for the pose job's single pass over the joints (index = joint).
  std::vector<uint8_t> action;                    // What the job does at the joint (internal code).
  std::vector<uint8_t> side;                      // 0 left, 1 right (for sided actions).
  std::vector<int> chain_index;                   // Position in the spine or neck chain.
  std::vector<uint32_t> group;                    // JointGroup bit of the joint, 0 = none.
  std::vector<Eigen::Vector3d> aim_local;         // Bone direction to aim, in the joint's rest frame.
  std::vector<uint8_t> has_aim;
  std::vector<Eigen::Quaterniond> faced_rest_rotations;  // facing * rest_world_rotations.
  std::vector<Eigen::Vector3d> faced_rest_positions;     // facing * rest_world_positions.
  int arm_reference[2] = {-1, -1};                // Joint whose motion the arm targets follow (chest).
};

// Largest skeleton the pose job handles (its per-frame scratch lives on the stack).
constexpr int kMaxWalkJoints = 1024;

// Builds the rig on a skeleton whose rest pose stands: give it the standing skeleton of a clip or rig
// (StandingSkeleton in walktune/skeleton/standing_pose.h), not a file's rest pose. Throws
// walktune::Error naming the missing roles when the map is incomplete, when bone lengths are
// degenerate, or when the pelvis does not stand above the feet (roles naming the wrong joints).
WalkRig BuildWalkRig(const Skeleton& skeleton, const RoleMap& roles);

// Joint indices (of rig's skeleton) that channel `channel` can change, from ChannelGroups(channel).
std::vector<int> ChannelJoints(const WalkRig& rig, int channel);

// Channel values of one frame as the pose job samples them: a sided channel's left curve at each
// side's own phase (the frame's time, and half a cycle earlier for the right side), a centre channel's
// value combined from both halves (ChannelCurves::Value). Entries of channels that are not centre or
// not sided are unused.
struct WalkChannelSamples {
  double side[2][kChannelCount];
  double centre[kChannelCount];
};

constexpr uint32_t kAllChannels = (1u << kChannelCount) - 1;

// Fields of the pose job's joint-major output (WalkPoseJob::out_fields): local translation, then the
// pose rotation's w, x, y, z.
enum PoseField { kPoseTx, kPoseTy, kPoseTz, kPoseQw, kPoseQx, kPoseQy, kPoseQz, kPoseFieldCount };

// Evaluates local poses for selected frames into caller-owned buffers. Allocates only on a thread's
// first run with a larger rig (the joint pass's per-thread scratch).
// Joints outside `groups` are left untouched in the output, so a caller can re-evaluate a subset of
// groups over a subset of frames in place (the annealer's one-parameter moves, see Influence()).
// Joints the procedure does not drive (fingers, a root above the pelvis, ...) belong to no group; they
// get their rest translation and identity pose rotation only when groups == kAllGroups.
struct WalkPoseJob {
  // Job input.
  const WalkRig* rig = nullptr;
  const double* params = nullptr;  // kParamCount values, within bounds (checked by Validate()).
  int frames_per_cycle = 0;        // K >= 4.
  const int* frames = nullptr;     // Frame indices to evaluate; nullptr = all output_frames frames.
  int frame_count = 0;             // Entries of `frames` (ignored when frames == nullptr).
  uint32_t groups = kAllGroups;    // JointGroup bits to write.
  // Job output: output_frames * joint_count entries each, [frame * joint_count + joint]; frame is the
  // actual frame index (not the position in `frames`).
  int output_frames = 0;
  Eigen::Vector3d* out_translations = nullptr;   // Local translations (root: world position).
  Eigen::Quaterniond* out_rotations = nullptr;   // Pose rotations (local = rest * pose).
  // Or, when both of the above are null, joint-major structure-of-arrays (what the objective's FK
  // reads): field f of joint j in frame k at out_fields[(j * kPoseFieldCount + f) * field_stride + k].
  double* out_fields = nullptr;
  int field_stride = 0;                          // >= output_frames.
  // Optional channel samples the caller keeps between runs (output_frames entries, [frame]): the job
  // samples only the channels of `resample_channels` into the evaluated frames' entries and reads the
  // others from there. A run with every channel fills it; after a change to a few parameters a run that
  // resamples the channels they enter (Influence().channels) gives the poses of a full run.
  WalkChannelSamples* channel_cache = nullptr;
  uint32_t resample_channels = kAllChannels;
  // Optional, with channel_cache: each frame's plan (output_frames entries, [frame]), kept the same
  // way. A run plans again, in the evaluated frames, only the parts of the plan (per side for the feet
  // and the arms) whose resampled channels changed in some bit, or every part when `replan` is set,
  // which it must be when a keyframe parameter PlanReadsParam() names changed and on the run that fills
  // the cache. Such runs also keep the sines and cosines of the plan's rotations in a per-thread memo,
  // which the runs without `replan` read (the same angle, the same bits).
  procedure_internal::FrameTargets* target_cache = nullptr;
  bool replan = true;

  // Validates job parameters (one kind of output buffer, K >= 4, frames within output_frames, params
  // finite and within bounds).
  bool Validate() const;
  // Runs the job; returns false (and does nothing) when Validate() fails.
  bool Run() const;
};

// Name of the joint-pass kernel the pose job runs on this CPU ("avx512", "avx2", "sse2"): the widest
// built and supported, picked once. The results are the same bits whichever it is.
const char* JointPassKernelName();

// Whether a frame's plan reads parameter `index` directly, not only through the channels it enters
// (the step length, width and height, the pelvis lead): a pose job with a target cache must replan
// when one of these changed.
bool PlanReadsParam(int index);

// A whole walk: `cycles` cycles of `frames_per_cycle` frames (cycles * K frames; it loops), as a
// Motion at `fps`. Throws walktune::Error (naming the parameter) on invalid parameters or counts.
Motion SynthesizeWalk(const WalkRig& rig, const std::vector<double>& params, int cycles,
                      int frames_per_cycle, double fps);

// Value of channel `channel` of the left-side curve at `phase` (any real; periodic, except
// kChFootProgress which grows by 1 per cycle). Exposed for tests and plots.
double ChannelCurve(const double* params, int channel, double phase);
// The four key values of a channel's left-side curve (K0..K3), as the parameters define them.
void ChannelKeys(const double* params, int channel, double out_keys[kKeyCount]);

}  // namespace walktune
