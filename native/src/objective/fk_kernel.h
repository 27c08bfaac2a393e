#pragma once

#include <cstddef>
#include <cstdint>

// The objective's hot loop: forward kinematics of local poses and the weighted distance of every joint
// to its target, for runs of frames. It is compiled once per vector width (fk_kernel_sse2.cpp,
// fk_kernel_avx2.cpp, fk_kernel_avx512.cpp, each from fk_kernel_body.h with its own instruction-set
// flags) and chosen at run time from what the CPU supports, so the shipped library runs on any x86-64
// and uses the wide registers where they exist. Every width performs the same operations in the same
// order on each frame (no fused multiply-add, no reassociation), so they all give the same bits.
//
// Layout. Everything is joint-major structure-of-arrays over frames with one field stride S (the
// cycle's frame count rounded up to whole eight-frame registers, buffers aligned to 64 bytes), so a
// register of frames is one aligned load and nothing is transposed in the loop.
//
// Plain pointers only: the per-width translation units must not share inline functions with the rest
// of the program (Eigen's, the standard library's), which the linker would merge whatever flags each
// copy was compiled with.
namespace walktune::objective_internal {

// Fields of one joint's local pose, pose[(j * kPoseFields + field) * S + k] (the pose job's
// joint-major output, walktune::PoseField, in the same order).
enum FkPoseField { kPx, kPy, kPz, kPw, kPqx, kPqy, kPqz, kPoseFields };
// Fields of one joint in the FK buffers, fk[(j * kFkFields + field) * S + k].
enum FkField { kWx, kWy, kWz, kQw, kQx, kQy, kQz, kTerm, kFkFields };

// Per-joint decisions of the FK loop.
enum FkJointFlag : uint8_t {
  kFkHasParent = 1u << 0,
  kFkNeedRotation = 1u << 1,  // Some joint hangs below it (a leaf's world rotation is never read).
  kFkRestIdentity = 1u << 2,  // Its rest rotation is the identity (BVH skeletons): one product less.
};

// Frames per register of the widest kernel: field strides are multiples of it.
constexpr int kFkMaxWidth = 8;

inline int FkStride(int frames) { return (frames + kFkMaxWidth - 1) / kFkMaxWidth * kFkMaxWidth; }

// What does not change between evaluations: the skeleton, weights and target, laid out for the loop.
struct FkModel {
  int joints = 0;
  int frames = 0;                   // K, frames of the cycle.
  int stride = 0;                   // S = FkStride(K).
  const int* parents = nullptr;     // Parent index, -1 for a root; parents come before children.
  const uint8_t* flags = nullptr;   // FkJointFlag bits per joint.
  const double* rest = nullptr;     // Rest rotation per joint: w, x, y, z.
  const double* weights = nullptr;  // Weight per joint.
  const double* target = nullptr;   // Target positions, [(j * 3 + axis) * S + k].
};

// `progression` holds the walking frame's progression per cycle frame (subtracted from world y).
struct FkKernel {
  int width;         // Doubles per register of the widest loop.
  const char* name;  // "scalar", "sse2", "avx2", "avx512".
  // FK and terms of `joints` (parents first, each parent up to date or listed before) over frames
  // [first, end) into fk.
  void (*update_range)(const FkModel& m, const double* pose, const int* joints, int joint_count, int first, int end,
                       const double* progression, double* fk);
  // Per-frame sums over every joint in index order into sum[0, K), the FK fields going to `scratch`
  // (an fk-sized buffer) and the terms straight into the sums.
  void (*frame_sums)(const FkModel& m, const double* pose, const double* progression, double* scratch,
                     double* sum);
};

// The kernel of one width (1 = plain doubles, 2 = SSE2, 4 = AVX2, 8 = AVX-512), or nullptr when this
// build or this CPU does not have it.
const FkKernel* FkKernelOfWidth(int width);
// The widest kernel this CPU runs.
const FkKernel& BestFkKernel();

// Per-width entry points (nullptr when the translation unit was built without the instruction set).
const FkKernel* FkKernelScalar();
const FkKernel* FkKernelSse2();
const FkKernel* FkKernelAvx2();
const FkKernel* FkKernelAvx512();

}  // namespace walktune::objective_internal
