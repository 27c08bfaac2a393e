#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "channel_curves.h"
#include "walktune/procedure/walk_procedure.h"

// The two halves of the pose job, shared by the straight walk (WalkPoseJob) and the walk along a path
// (PathWalkJob): a frame is first planned as world-space targets, then one pass over the joints turns
// the targets into local poses.
namespace walktune::procedure_internal {

constexpr double kDeg = M_PI / 180.0;
// Planned feet are kept within this fraction of the leg's full reach: a knee that is never quite
// straight keeps the IK's knee angle smooth (its derivative is infinite at full extension).
constexpr double kReachFraction = 0.99;
// Toe-down pitch over which the foot's roll over its ball sets in (see PlanFrame).
constexpr double kRollOnsetRad = 3.0 * kDeg;
// Width of the smooth minimum that lowers the pelvis to keep feet in reach, in leg lengths.
constexpr double kReachSoftness = 0.02;

inline Eigen::Quaterniond AxisAngle(double angle, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis));
}

// The rotations of a frame's plan that AxisAngle builds from a channel's angle, numbered for
// HalfAngleMemo.
enum PlanRotation : int {
  kRotFootPitch = 0,     // + side
  kRotToePitch = 2,      // + side
  kRotClavicle = 4,      // + side
  kRotAbduction = 6,     // + side
  kRotArmFlex = 8,       // + 3 * side + joint (shoulder, elbow, wrist)
  kRotPelvisYaw = 14,
  kRotPelvisRoll,
  kRotPelvisTilt,
  kRotSpineTwist,
  kRotSpineSideBend,
  kRotSpinePitch,
  kRotHeadYaw,
  kRotHeadPitch,
  kPlanRotationCount,
};

// Sines and cosines of the half angles one frame's plan used last, two per rotation. A proposal that
// moves one channel replans a part whose other rotations keep their angles, and the same half angle
// gives the same sine and cosine bits, so those are looked up instead of recomputed (the C library's
// sincos is most of a plan's cost). A pure cache: an entry is used only when its key matches to the bit.
struct HalfAngleMemo {
  struct Entry {
    uint64_t key[2] = {~0ull, ~0ull};  // Bits of the half angle (never a NaN's: angles are finite).
    double sin[2] = {0, 0}, cos[2] = {0, 0};
    int next = 0;
  };
  Entry rotation[kPlanRotationCount];
  bool lookup = false;  // Stored always, looked up only when set.
};

// AxisAngle(angle, axis) as Eigen builds it (w = cos(angle / 2), vec = sin(angle / 2) * axis), its sine
// and cosine taken from `memo` when it holds them for rotation `r` (memo may be null).
inline Eigen::Quaterniond AxisAngle(double angle, const Eigen::Vector3d& axis, HalfAngleMemo* memo, int r) {
  if (memo == nullptr) return AxisAngle(angle, axis);
  const double ha = 0.5 * angle;
  uint64_t key;
  std::memcpy(&key, &ha, sizeof(key));
  HalfAngleMemo::Entry& e = memo->rotation[r];
  double s, c;
  if (memo->lookup && e.key[0] == key) {
    s = e.sin[0], c = e.cos[0];
  } else if (memo->lookup && e.key[1] == key) {
    s = e.sin[1], c = e.cos[1];
  } else {
    s = std::sin(ha), c = std::cos(ha);
    e.key[e.next] = key, e.sin[e.next] = s, e.cos[e.next] = c;
    e.next ^= 1;
  }
  Eigen::Quaterniond q;
  q.w() = c;
  q.vec() = s * axis;
  return q;
}

// Smooth minimum: never above min(a, b), within k/2 of it, infinitely differentiable. A hard min would
// put a velocity jump where the reach limit starts to bind.
inline double SoftMin(double a, double b, double k) {
  return 0.5 * (a + b - std::sqrt((a - b) * (a - b) + k * k));
}

// Everything of one frame that does not depend on the joint being written, in world space.
struct FrameTargets {
  Eigen::Vector3d pelvis;
  Eigen::Quaterniond pelvis_delta;   // World rotation applied to the faced rest pelvis.
  Eigen::Quaterniond spine_step;     // Per spine joint share of the chest rotation.
  Eigen::Quaterniond spine_total;
  Eigen::Quaterniond neck_step;      // Per neck/head joint share of the head rotation.
  Eigen::Vector3d ankle[2];
  Eigen::Quaterniond foot[2];        // World delta of the foot.
  Eigen::Quaterniond toe[2];
  Eigen::Vector3d pole[2];
  double clavicle[2], swing[2], abduction[2], elbow[2], wrist[2];
  // The hanging arm direction after the abduction, shared by the side's shoulder, elbow and wrist.
  Eigen::Vector3d abducted_down[2];
  // What the joints take from those: the clavicle's swing in the chest's frame, and the shoulder's,
  // elbow's and wrist's bone directions in it (abducted_down flexed by the swing and the joints above).
  Eigen::Quaterniond clavicle_rotation[2];
  Eigen::Vector3d arm_dir[2][3];
};

// Lowers `pelvis.z()` smoothly where a planned ankle would be out of reach of its hip. Symmetric in the
// two legs, so a mirrored frame half a cycle later gets the same height. `softness` is the smooth
// minimum's width in leg lengths.
void LimitPelvisReach(const WalkRig& rig, const Eigen::Quaterniond& pelvis_delta, const Eigen::Vector3d ankle[2],
                      Eigen::Vector3d* pelvis, double softness = kReachSoftness);

// Arm targets of side s (0 left, 1 right) from the left curves' values at that side's own phase,
// left[channel] (ChannelCurves::Left; mirrored for the right side).
void SetArmTargets(const double* left, int s, FrameTargets* f, HalfAngleMemo* memo = nullptr);
// Pelvis rotation in the walking frame from the centre channels' values at a cycle time,
// value[channel] (ChannelCurves::Value); *yaw_rotation gets its yaw part, which the knee poles follow.
Eigen::Quaterniond PelvisRotation(const double* value, Eigen::Quaterniond* yaw_rotation,
                                  HalfAngleMemo* memo = nullptr);
// Trunk targets (spine and neck shares of the chest and head rotations) from the same values.
void SetTrunkTargets(const WalkRig& rig, const double* value, FrameTargets* f, HalfAngleMemo* memo = nullptr);

// Where EvaluateFrames writes local poses: Eigen arrays [frame * joint_count + joint], or (when those
// are null) joint-major fields as WalkPoseJob::out_fields lays them out.
struct PoseSink {
  Eigen::Vector3d* t = nullptr;
  Eigen::Quaterniond* r = nullptr;
  size_t joint_count = 0;
  double* fields = nullptr;
  size_t stride = 0;

  void Write(int frame, int j, const Eigen::Vector3d& translation, const Eigen::Quaterniond& rotation) const {
    if (t) {
      const size_t at = size_t(frame) * joint_count + size_t(j);
      t[at] = translation;
      r[at] = rotation;
      return;
    }
    double* o = fields + size_t(j) * kPoseFieldCount * stride + size_t(frame);
    o[kPoseTx * stride] = translation.x();
    o[kPoseTy * stride] = translation.y();
    o[kPoseTz * stride] = translation.z();
    o[kPoseQw * stride] = rotation.w();
    o[kPoseQx * stride] = rotation.x();
    o[kPoseQy * stride] = rotation.y();
    o[kPoseQz * stride] = rotation.z();
  }
};

// One pass over the joints in parent-first order (those rig.visit_joints lists for `groups`) for
// `count` frames: targets[i] planned for frame frames[i] (i when frames is null). Writes the joints of
// `groups` of those frames.
void EvaluateFrames(const WalkRig& rig, const FrameTargets* const* targets, const int* frames, int count,
                    uint32_t groups, const PoseSink& out);

}  // namespace walktune::procedure_internal
