#pragma once

#include <cstddef>
#include <cstdint>

#include "walktune/procedure/params.h"

// The pose job's joint pass over a block of frames, compiled once per vector width
// (joint_pass_sse2.cpp, _avx2.cpp, _avx512.cpp) and picked at run time from what the CPU supports, as
// the objective's FK kernel is. What crosses between those translation units is plain data: no Eigen
// and no inline functions, which the linker could otherwise merge with a copy built for another
// instruction set.
namespace walktune::procedure_internal {

constexpr int kPassLanes = 8;  // Frames of a block: one AVX-512 register per component.

struct LaneQuat {
  alignas(64) double w[kPassLanes];
  alignas(64) double x[kPassLanes];
  alignas(64) double y[kPassLanes];
  alignas(64) double z[kPassLanes];
};

struct LaneVec {
  alignas(64) double x[kPassLanes];
  alignas(64) double y[kPassLanes];
  alignas(64) double z[kPassLanes];
};

// The planned targets of a block's frames (FrameTargets, component by component), plus what the arms
// derive from them per frame.
struct BlockTargets {
  LaneVec pelvis;
  LaneQuat pelvis_delta, spine_step, spine_total, neck_step;
  LaneVec ankle[2], pole[2];
  LaneQuat foot[2], toe[2];
  LaneQuat clavicle[2];   // AxisAngle(-clavicle, Z): the clavicle's swing in the chest's frame.
  LaneVec arm_dir[2][3];  // AxisAngle(flex, X) * abducted_down of the shoulder, elbow and wrist.
};

// The rig as the pass reads it: WalkRig's per-joint arrays as raw pointers (quaternions x, y, z, w and
// vectors x, y, z, as Eigen stores them), and the joints to visit for the block's groups.
struct JointPassRig {
  const int* visit = nullptr;  // Joints in parent-first order.
  int visit_count = 0;
  const int* parents = nullptr;
  const uint8_t* action = nullptr;
  const uint8_t* side = nullptr;
  const uint8_t* has_aim = nullptr;
  const int* chain_index = nullptr;
  const uint32_t* group = nullptr;
  const double* rest_rotations = nullptr;        // Skeleton rest rotations, 4 per joint.
  const double* rest_translations = nullptr;     // 3 per joint.
  const double* faced_rest_rotations = nullptr;  // 4 per joint.
  const double* aim_local = nullptr;             // 3 per joint.
  double thigh[2] = {0, 0}, shin[2] = {0, 0};
  int pelvis = 0, arm_reference[2] = {0, 0}, neck_count = 0;
};

// Fields of the joint-major output, as WalkPoseJob::out_fields lays them out (PoseField).
enum PassField { kPassTx, kPassTy, kPassTz, kPassQw, kPassQx, kPassQy, kPassQz, kPassFieldCount };

// Where the local poses go: joint-major fields (WalkPoseJob::out_fields) when `fields` is set, else
// frame-major arrays of translations (3 doubles each) and rotations (x, y, z, w) of joint_count entries
// per frame.
struct PassOutput {
  double* fields = nullptr;
  size_t stride = 0;
  double* translations = nullptr;
  double* rotations = nullptr;
  size_t joint_count = 0;
};

struct JointPassKernel {
  int width;         // Doubles per register the kernel was compiled for.
  const char* name;  // "sse2", "avx2", "avx512".
  // Poses the lanes of one block: frame_of_lane[l] for l < count are written (the other lanes are
  // computed and dropped). W and pos are per-joint scratch of rig joint count entries.
  void (*evaluate_block)(const JointPassRig& rig, const BlockTargets& t, const int* frame_of_lane, int count,
                         uint32_t groups, const PassOutput& out, LaneQuat* W, LaneVec* pos);
};

// nullptr when this build has no kernel of that width.
const JointPassKernel* JointPassSse2();
const JointPassKernel* JointPassAvx2();
const JointPassKernel* JointPassAvx512();
// The widest kernel built and run by this CPU.
const JointPassKernel& BestJointPassKernel();

// Lanes of an aim whose two directions are almost opposite, which Eigen solves with an SVD: recomputed
// with Eigen itself (in the baseline translation unit). c[l] is the cosine between the directions.
void AimOpposite(const LaneQuat& base, const LaneVec& from, const LaneVec& to, const double* c, LaneQuat* r);

}  // namespace walktune::procedure_internal
