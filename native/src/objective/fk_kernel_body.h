// The FK kernel's arithmetic, written once over a register type and included by each per-width
// translation unit (fk_kernel_*.cpp), which compiles it with its own instruction-set flags. No include
// guard and everything in an unnamed namespace on purpose: each translation unit gets its own copy,
// and nothing here may be merged by the linker with a copy built for another instruction set (which is
// also why it uses no Eigen or standard-library functions, only intrinsics and plain arithmetic).
#include <cstddef>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__AVX2__) || defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "fk_kernel.h"

// The per-frame body is forced inline into its frame loop; as a call it would reload the run's
// pointers every time.
#if defined(__GNUC__)
#define WALKTUNE_FK_INLINE inline __attribute__((always_inline))
#else
#define WALKTUNE_FK_INLINE inline
#endif

namespace walktune::objective_internal {
namespace {

// One frame as a plain double. The square root is the builtin (correctly rounded, as the packed
// instructions are), not std::sqrt, which is an inline function shared with other translation units.
struct Pack1 {
  double v;
  static constexpr int kWidth = 1;
  static Pack1 Load(const double* p) { return {*p}; }
  static Pack1 Set(double x) { return {x}; }
  void Store(double* p) const { *p = v; }
  friend Pack1 operator+(Pack1 a, Pack1 b) { return {a.v + b.v}; }
  friend Pack1 operator-(Pack1 a, Pack1 b) { return {a.v - b.v}; }
  friend Pack1 operator*(Pack1 a, Pack1 b) { return {a.v * b.v}; }
  friend Pack1 Sqrt(Pack1 a) { return {__builtin_sqrt(a.v)}; }
};

#if defined(__SSE2__)
// Two frames in SSE2 registers (part of x86-64's baseline).
struct Pack2 {
  __m128d v;
  static constexpr int kWidth = 2;
  static Pack2 Load(const double* p) { return {_mm_loadu_pd(p)}; }
  static Pack2 Set(double x) { return {_mm_set1_pd(x)}; }
  void Store(double* p) const { _mm_storeu_pd(p, v); }
  friend Pack2 operator+(Pack2 a, Pack2 b) { return {_mm_add_pd(a.v, b.v)}; }
  friend Pack2 operator-(Pack2 a, Pack2 b) { return {_mm_sub_pd(a.v, b.v)}; }
  friend Pack2 operator*(Pack2 a, Pack2 b) { return {_mm_mul_pd(a.v, b.v)}; }
  friend Pack2 Sqrt(Pack2 a) { return {_mm_sqrt_pd(a.v)}; }
};
#endif

#if defined(__AVX2__)
// Four frames in AVX registers.
struct Pack4 {
  __m256d v;
  static constexpr int kWidth = 4;
  static Pack4 Load(const double* p) { return {_mm256_loadu_pd(p)}; }
  static Pack4 Set(double x) { return {_mm256_set1_pd(x)}; }
  void Store(double* p) const { _mm256_storeu_pd(p, v); }
  friend Pack4 operator+(Pack4 a, Pack4 b) { return {_mm256_add_pd(a.v, b.v)}; }
  friend Pack4 operator-(Pack4 a, Pack4 b) { return {_mm256_sub_pd(a.v, b.v)}; }
  friend Pack4 operator*(Pack4 a, Pack4 b) { return {_mm256_mul_pd(a.v, b.v)}; }
  friend Pack4 Sqrt(Pack4 a) { return {_mm256_sqrt_pd(a.v)}; }
};
#endif

#if defined(__AVX512F__)
// Eight frames in AVX-512 registers.
struct Pack8 {
  __m512d v;
  static constexpr int kWidth = 8;
  static Pack8 Load(const double* p) { return {_mm512_loadu_pd(p)}; }
  static Pack8 Set(double x) { return {_mm512_set1_pd(x)}; }
  void Store(double* p) const { _mm512_storeu_pd(p, v); }
  friend Pack8 operator+(Pack8 a, Pack8 b) { return {_mm512_add_pd(a.v, b.v)}; }
  friend Pack8 operator-(Pack8 a, Pack8 b) { return {_mm512_sub_pd(a.v, b.v)}; }
  friend Pack8 operator*(Pack8 a, Pack8 b) { return {_mm512_mul_pd(a.v, b.v)}; }
  friend Pack8 Sqrt(Pack8 a) { return {_mm512_sqrt_pd(a.v)}; }
};
#endif

// Hamilton product a * b, with Eigen's grouping of the terms for double quaternions on SSE2 and NEON
// (Geometry_SIMD.h): the objective then gives the bits Eigen's own quaternion product gives, so values,
// annealing paths and the shipped gait library do not depend on which FK computed them.
template <typename P>
WALKTUNE_FK_INLINE void Multiply(P aw, P ax, P ay, P az, P bw, P bx, P by, P bz, P* w, P* x, P* y, P* z) {
  *x = (aw * bx + ay * bz) - (az * by - ax * bw);
  *y = (aw * by + ay * bw) + (az * bx - ax * bz);
  *z = (aw * bz - ay * bx) + (az * bw + ax * by);
  *w = (aw * bw - ay * by) - (az * bz + ax * bx);
}

// One joint's fields, each pointer at frame 0 of its first field (fields S apart).
struct JointRun {
  const double* pose;    // kPoseFields fields.
  const double* parent;  // The parent's kFkFields fields (unused for a root).
  double* out;           // The joint's kFkFields fields.
  const double* target;  // x, y, z.
  const double* progression;
  double* sum;           // Per-frame sums (kSumOnly).
  double rw, rx, ry, rz, weight;
  size_t S;
};

// FK and weighted distance of frames [k, k + P::kWidth) of one joint. The arithmetic is Eigen's: q * v
// as v + w (2 u x v) + u x (2 u x v), and Multiply for rotations. kSumOnly: the term is added to the
// frame's sum instead of being stored, and a leaf's position (which no joint reads) is not stored.
template <typename P, bool kHasParent, bool kNeedRotation, bool kRestIdentity, bool kSumOnly>
WALKTUNE_FK_INLINE void JointPack(const JointRun& r, size_t k) {
  const size_t S = r.S;
  const double* a = r.pose + k;
  const double* pf = r.parent + k;
  double* o = r.out + k;
  P lw = P::Load(a + kPw * S), lx = P::Load(a + kPqx * S), ly = P::Load(a + kPqy * S), lz = P::Load(a + kPqz * S);
  const P vx = P::Load(a + kPx * S), vy = P::Load(a + kPy * S), vz = P::Load(a + kPz * S);
  if (!kRestIdentity) {
    const P rw = P::Set(r.rw), rx = P::Set(r.rx), ry = P::Set(r.ry), rz = P::Set(r.rz);
    P aw, ax, ay, az;
    Multiply(rw, rx, ry, rz, lw, lx, ly, lz, &aw, &ax, &ay, &az);
    lw = aw, lx = ax, ly = ay, lz = az;
  }
  P px = vx, py = vy, pz = vz;
  if (kHasParent) {
    const P pw = P::Load(pf + kQw * S), ux = P::Load(pf + kQx * S), uy = P::Load(pf + kQy * S),
            uz = P::Load(pf + kQz * S);
    const P two = P::Set(2.0);
    const P cx = two * (uy * vz - uz * vy), cy = two * (uz * vx - ux * vz), cz = two * (ux * vy - uy * vx);
    px = P::Load(pf + kWx * S) + (vx + pw * cx + (uy * cz - uz * cy));
    py = P::Load(pf + kWy * S) + (vy + pw * cy + (uz * cx - ux * cz));
    pz = P::Load(pf + kWz * S) + (vz + pw * cz + (ux * cy - uy * cx));
    if (kNeedRotation) {
      P qw, qx, qy, qz;
      Multiply(pw, ux, uy, uz, lw, lx, ly, lz, &qw, &qx, &qy, &qz);
      qw.Store(o + kQw * S);
      qx.Store(o + kQx * S);
      qy.Store(o + kQy * S);
      qz.Store(o + kQz * S);
    }
  } else if (kNeedRotation) {
    lw.Store(o + kQw * S);
    lx.Store(o + kQx * S);
    ly.Store(o + kQy * S);
    lz.Store(o + kQz * S);
  }
  if (!kSumOnly || kNeedRotation) {
    px.Store(o + kWx * S);
    py.Store(o + kWy * S);
    pz.Store(o + kWz * S);
  }
  const double* target = r.target + k;
  const P ex = px - P::Load(target), ey = (py - P::Load(target + S)) - P::Load(r.progression + k),
          ez = pz - P::Load(target + 2 * S);
  const P term = P::Set(r.weight) * Sqrt(ex * ex + ey * ey + ez * ez);
  if (kSumOnly)
    (P::Load(r.sum + k) + term).Store(r.sum + k);
  else
    term.Store(o + kTerm * S);
}

// Frames [first, end) of one joint, the widest registers first.
template <int kMaxWidth, bool kHasParent, bool kNeedRotation, bool kRestIdentity, bool kSumOnly>
void JointFrames(const JointRun& r, int first, int end) {
  size_t k = size_t(first);
  const size_t e = size_t(end);
#if defined(__AVX512F__)
  if (kMaxWidth >= 8)
    for (; k + 8 <= e; k += 8) JointPack<Pack8, kHasParent, kNeedRotation, kRestIdentity, kSumOnly>(r, k);
#endif
#if defined(__AVX2__)
  if (kMaxWidth >= 4)
    for (; k + 4 <= e; k += 4) JointPack<Pack4, kHasParent, kNeedRotation, kRestIdentity, kSumOnly>(r, k);
#endif
#if defined(__SSE2__)
  if (kMaxWidth >= 2)
    for (; k + 2 <= e; k += 2) JointPack<Pack2, kHasParent, kNeedRotation, kRestIdentity, kSumOnly>(r, k);
#endif
  for (; k < e; ++k) JointPack<Pack1, kHasParent, kNeedRotation, kRestIdentity, kSumOnly>(r, k);
}

// One joint's frames with its flags turned into template arguments, so the frame loop has no branch.
template <int kMaxWidth, bool kSumOnly>
void JointFramesOf(uint8_t flags, const JointRun& r, int first, int end) {
  switch (flags & 7u) {
    case 0: return JointFrames<kMaxWidth, false, false, false, kSumOnly>(r, first, end);
    case kFkRestIdentity: return JointFrames<kMaxWidth, false, false, true, kSumOnly>(r, first, end);
    case kFkNeedRotation: return JointFrames<kMaxWidth, false, true, false, kSumOnly>(r, first, end);
    case kFkNeedRotation | kFkRestIdentity: return JointFrames<kMaxWidth, false, true, true, kSumOnly>(r, first, end);
    case kFkHasParent: return JointFrames<kMaxWidth, true, false, false, kSumOnly>(r, first, end);
    case kFkHasParent | kFkRestIdentity: return JointFrames<kMaxWidth, true, false, true, kSumOnly>(r, first, end);
    case kFkHasParent | kFkNeedRotation: return JointFrames<kMaxWidth, true, true, false, kSumOnly>(r, first, end);
    default: return JointFrames<kMaxWidth, true, true, true, kSumOnly>(r, first, end);
  }
}

inline JointRun RunOf(const FkModel& m, int j, const double* pose, const double* progression, double* fk,
                      double* sum) {
  const size_t S = size_t(m.stride);
  const int p = m.parents[j];
  JointRun r;
  r.pose = pose + size_t(j) * kPoseFields * S;
  r.parent = fk + size_t(p >= 0 ? p : 0) * kFkFields * S;
  r.out = fk + size_t(j) * kFkFields * S;
  r.target = m.target + size_t(j) * 3 * S;
  r.progression = progression;
  r.sum = sum;
  r.rw = m.rest[4 * j], r.rx = m.rest[4 * j + 1], r.ry = m.rest[4 * j + 2], r.rz = m.rest[4 * j + 3];
  r.weight = m.weights[j];
  r.S = S;
  return r;
}

template <int kMaxWidth>
void UpdateRange(const FkModel& m, const double* pose, const int* joints, int joint_count, int first, int end,
                 const double* progression, double* fk) {
  // Joint-major: each joint's frames are independent of one another, its parent's are already done.
  for (int i = 0; i < joint_count; ++i) {
    const int j = joints[i];
    JointFramesOf<kMaxWidth, false>(m.flags[j], RunOf(m, j, pose, progression, fk, nullptr), first, end);
  }
}

template <int kMaxWidth>
void FrameSums(const FkModel& m, const double* pose, const double* progression, double* scratch, double* sum) {
  // Frame sums in joint order, as a frame-by-frame loop would add them.
  for (int k = 0; k < m.frames; ++k) sum[k] = 0.0;
  for (int j = 0; j < m.joints; ++j)
    JointFramesOf<kMaxWidth, true>(m.flags[j], RunOf(m, j, pose, progression, scratch, sum), 0, m.frames);
}

}  // namespace
}  // namespace walktune::objective_internal
