// The pose job's second half: the planned targets of a run of frames, a block at a time, through the
// widest joint-pass kernel the CPU runs (joint_pass_kernel.h).
#include <algorithm>
#include <vector>

#include "../math/cpu_width.h"
#include "joint_pass_kernel.h"
#include "walk_frame.h"

namespace walktune::procedure_internal {
namespace {

void SetLane(LaneQuat* q, int l, const Eigen::Quaterniond& v) {
  q->w[l] = v.w(), q->x[l] = v.x(), q->y[l] = v.y(), q->z[l] = v.z();
}
void SetLane(LaneVec* q, int l, const Eigen::Vector3d& v) { q->x[l] = v.x(), q->y[l] = v.y(), q->z[l] = v.z(); }
Eigen::Quaterniond GetLane(const LaneQuat& q, int l) { return Eigen::Quaterniond(q.w[l], q.x[l], q.y[l], q.z[l]); }
Eigen::Vector3d GetLane(const LaneVec& v, int l) { return Eigen::Vector3d(v.x[l], v.y[l], v.z[l]); }

// The block's targets component by component.
void Transpose(const FrameTargets* const* f, bool trunk, const bool arms[2], BlockTargets* b) {
  for (int l = 0; l < kPassLanes; ++l) {
    const FrameTargets& t = *f[l];
    SetLane(&b->pelvis, l, t.pelvis);
    SetLane(&b->pelvis_delta, l, t.pelvis_delta);
    if (trunk) {  // Planned only when the trunk or an arm is evaluated.
      SetLane(&b->spine_step, l, t.spine_step);
      SetLane(&b->spine_total, l, t.spine_total);
      SetLane(&b->neck_step, l, t.neck_step);
    }
    for (int s = 0; s < 2; ++s) {
      SetLane(&b->ankle[s], l, t.ankle[s]);
      SetLane(&b->pole[s], l, t.pole[s]);
      SetLane(&b->foot[s], l, t.foot[s]);
      SetLane(&b->toe[s], l, t.toe[s]);
      if (!arms[s]) continue;
      SetLane(&b->clavicle[s], l, t.clavicle_rotation[s]);
      for (int a = 0; a < 3; ++a) SetLane(&b->arm_dir[s][a], l, t.arm_dir[s][a]);
    }
  }
}

const JointPassKernel& PickKernel() {
  static const JointPassKernel* best = [] {
    if (CpuRunsDoubleWidth(8))
      if (const JointPassKernel* k = JointPassAvx512()) return k;
    if (CpuRunsDoubleWidth(4))
      if (const JointPassKernel* k = JointPassAvx2()) return k;
    return JointPassSse2();
  }();
  return *best;
}

// Per-thread scratch: world rotation and position per joint for one block. Grown, never shrunk, so a
// thread allocates only on its first block of a larger rig.
struct PassScratch {
  std::vector<LaneQuat> W;
  std::vector<LaneVec> pos;
};

template <typename T>
const double* Doubles(const std::vector<T>& v) {
  return reinterpret_cast<const double*>(v.data());
}

}  // namespace

void AimOpposite(const LaneQuat& base, const LaneVec& from, const LaneVec& to, const double* c, LaneQuat* r) {
  for (int l = 0; l < kPassLanes; ++l) {
    if (!(c[l] < -1.0 + Eigen::NumTraits<double>::dummy_precision())) continue;
    if (GetLane(to, l).squaredNorm() < 1e-24) continue;
    SetLane(r, l, Eigen::Quaterniond::FromTwoVectors(GetLane(from, l), GetLane(to, l)) * GetLane(base, l));
  }
}

const JointPassKernel& BestJointPassKernel() { return PickKernel(); }

}  // namespace walktune::procedure_internal

namespace walktune {

const char* JointPassKernelName() { return procedure_internal::BestJointPassKernel().name; }

}  // namespace walktune

namespace walktune::procedure_internal {

void EvaluateFrames(const WalkRig& rig, const FrameTargets* const* targets, const int* frames, int count,
                    uint32_t groups, const PoseSink& out) {
  static_assert(int(kPassTx) == kPoseTx && int(kPassQw) == kPoseQw && int(kPassQz) == kPoseQz &&
                    int(kPassFieldCount) == kPoseFieldCount,
                "the kernels write the pose job's fields in its order");
  static_assert(sizeof(Eigen::Quaterniond) == 4 * sizeof(double) && sizeof(Eigen::Vector3d) == 3 * sizeof(double),
                "the kernels read Eigen's arrays as plain doubles");
  const Skeleton& sk = *rig.skeleton;
  JointPassRig r;
  const std::vector<int>& visit = rig.visit_joints[groups & kAllGroups];
  // A rig built by hand may lack the visit lists; then every joint is visited.
  thread_local std::vector<int> every;
  if (visit.empty() && groups != 0) {
    every.resize(size_t(rig.joint_count));
    for (int j = 0; j < rig.joint_count; ++j) every[size_t(j)] = j;
    r.visit = every.data();
    r.visit_count = rig.joint_count;
  } else {
    r.visit = visit.data();
    r.visit_count = int(visit.size());
  }
  r.parents = sk.parents.data();
  r.action = rig.action.data();
  r.side = rig.side.data();
  r.has_aim = rig.has_aim.data();
  r.chain_index = rig.chain_index.data();
  r.group = rig.group.data();
  r.rest_rotations = Doubles(sk.rest_rotations);
  r.rest_translations = Doubles(sk.rest_translations);
  r.faced_rest_rotations = Doubles(rig.faced_rest_rotations);
  r.aim_local = Doubles(rig.aim_local);
  for (int s = 0; s < 2; ++s) {
    r.thigh[s] = rig.thigh_m[s];
    r.shin[s] = rig.shin_m[s];
    r.arm_reference[s] = rig.arm_reference[s];
  }
  r.pelvis = rig.roles.pelvis;
  r.neck_count = int(rig.roles.neck.size());

  PassOutput o;
  o.fields = out.fields;
  o.stride = out.stride;
  o.translations = reinterpret_cast<double*>(out.t);
  o.rotations = reinterpret_cast<double*>(out.r);
  o.joint_count = out.joint_count;

  thread_local PassScratch scratch;
  if (scratch.W.size() < size_t(rig.joint_count)) {
    scratch.W.resize(size_t(rig.joint_count));
    scratch.pos.resize(size_t(rig.joint_count));
  }
  const bool arms[2] = {(groups & kGroupLeftArm) != 0, (groups & kGroupRightArm) != 0};
  const bool trunk = (groups & (kGroupTrunk | kGroupLeftArm | kGroupRightArm)) != 0;
  const JointPassKernel& kernel = BestJointPassKernel();
  BlockTargets block;
  for (int first = 0; first < count; first += kPassLanes) {
    const int n = std::min(kPassLanes, count - first);
    const FrameTargets* lane_targets[kPassLanes];
    int frame_of_lane[kPassLanes];
    // A short last block repeats its last frame in the spare lanes, which are computed and not written.
    for (int l = 0; l < kPassLanes; ++l) {
      const int i = first + std::min(l, n - 1);
      lane_targets[l] = targets[i];
      frame_of_lane[l] = frames ? frames[i] : i;
    }
    Transpose(lane_targets, trunk, arms, &block);
    kernel.evaluate_block(r, block, frame_of_lane, n, groups, o, scratch.W.data(), scratch.pos.data());
  }
}

}  // namespace walktune::procedure_internal
