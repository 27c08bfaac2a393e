#include "walktune/objective/walk_objective.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "walktune/error.h"

namespace walktune {
namespace {

// Fields of one joint in the FK buffers (each an array over the cycle's frames).
enum FkField { kWx, kWy, kWz, kQw, kQx, kQy, kQz, kTerm, kFkFields };

// Two frames at a time in SSE2 registers (part of x86-64's baseline, so no machine-specific flags), or
// one frame as a plain double: the FK loop below is written once over this type. The compiler does not
// vectorise that loop by itself (std::sqrt keeps a scalar errno path without -fno-math-errno), and
// packed operations round exactly as scalar ones do, so both widths give the same bits.
#ifdef __SSE2__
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
  // Frames k and k + 1 of frame-major poses (stride in doubles), transposed in registers.
  static void LoadVector(const double* a, size_t stride, Pack2* x, Pack2* y, Pack2* z) {
    const __m128d a01 = _mm_loadu_pd(a), b01 = _mm_loadu_pd(a + stride);
    x->v = _mm_unpacklo_pd(a01, b01);
    y->v = _mm_unpackhi_pd(a01, b01);
    z->v = _mm_loadh_pd(_mm_load_sd(a + 2), a + stride + 2);
  }
  static void LoadQuaternion(const double* a, size_t stride, Pack2* w, Pack2* x, Pack2* y, Pack2* z) {
    const __m128d axy = _mm_loadu_pd(a), bxy = _mm_loadu_pd(a + stride);
    const __m128d azw = _mm_loadu_pd(a + 2), bzw = _mm_loadu_pd(a + stride + 2);
    x->v = _mm_unpacklo_pd(axy, bxy);
    y->v = _mm_unpackhi_pd(axy, bxy);
    z->v = _mm_unpacklo_pd(azw, bzw);
    w->v = _mm_unpackhi_pd(azw, bzw);
  }
};
#endif
struct Pack1 {
  double v;
  static constexpr int kWidth = 1;
  static Pack1 Load(const double* p) { return {*p}; }
  static Pack1 Set(double x) { return {x}; }
  void Store(double* p) const { *p = v; }
  friend Pack1 operator+(Pack1 a, Pack1 b) { return {a.v + b.v}; }
  friend Pack1 operator-(Pack1 a, Pack1 b) { return {a.v - b.v}; }
  friend Pack1 operator*(Pack1 a, Pack1 b) { return {a.v * b.v}; }
  friend Pack1 Sqrt(Pack1 a) { return {std::sqrt(a.v)}; }
  static void LoadVector(const double* a, size_t, Pack1* x, Pack1* y, Pack1* z) {
    x->v = a[0], y->v = a[1], z->v = a[2];
  }
  static void LoadQuaternion(const double* a, size_t, Pack1* w, Pack1* x, Pack1* y, Pack1* z) {
    x->v = a[0], y->v = a[1], z->v = a[2], w->v = a[3];  // Eigen stores x, y, z, w.
  }
};

// Per-joint constants of the FK loop.
struct JointConstants {
  double rw, rx, ry, rz;  // Rest rotation.
  double weight;
};

// Hamilton product a * b, with Eigen's grouping of the terms for double quaternions on SSE2 and NEON
// (Geometry_SIMD.h): the objective then gives the bits Eigen's own quaternion product gives, so values,
// annealing paths and the shipped gait library do not depend on which FK computed them.
template <typename P>
inline void Multiply(P aw, P ax, P ay, P az, P bw, P bx, P by, P bz, P* w, P* x, P* y, P* z) {
  *x = (aw * bx + ay * bz) - (az * by - ax * bw);
  *y = (aw * by + ay * bw) + (az * bx - ax * bz);
  *z = (aw * bz - ay * bx) + (az * bw + ax * by);
  *w = (aw * bw - ay * by) - (az * bz + ax * bx);
}

// FK and weighted distance of frames [k, k + P::kWidth) of one joint. The local poses are frame-major
// (as the pose job writes them): tv and qv point at frame k's, the next frame's are a row further.
// Target and progression are indexed by the cycle frame k (field stride K); the FK fields by kf (field
// stride Kf), the same frame in a buffer that may hold only a block of frames. The arithmetic is
// Eigen's: q * v as v + w (2 u x v) + u x (2 u x v), and Multiply for rotations.
template <typename P, bool kHasParent, bool kNeedRotation, bool kRestIdentity>
inline void JointPack(int k, int K, int kf, int Kf, const double* tv, size_t t_row, const double* qv, size_t q_row,
                      const JointConstants& c, const double* __restrict pf, const double* __restrict target,
                      const double* __restrict prog, double* __restrict o) {
  P lw, lx, ly, lz, vx, vy, vz;
  P::LoadQuaternion(qv, q_row, &lw, &lx, &ly, &lz);
  P::LoadVector(tv, t_row, &vx, &vy, &vz);
  if (!kRestIdentity) {
    const P rw = P::Set(c.rw), rx = P::Set(c.rx), ry = P::Set(c.ry), rz = P::Set(c.rz);
    P aw, ax, ay, az;
    Multiply(rw, rx, ry, rz, lw, lx, ly, lz, &aw, &ax, &ay, &az);
    lw = aw, lx = ax, ly = ay, lz = az;
  }
  P px = vx, py = vy, pz = vz;
  if (kHasParent) {
    const P pw = P::Load(pf + kQw * Kf + kf), ux = P::Load(pf + kQx * Kf + kf), uy = P::Load(pf + kQy * Kf + kf),
            uz = P::Load(pf + kQz * Kf + kf);
    const P two = P::Set(2.0);
    const P cx = two * (uy * vz - uz * vy), cy = two * (uz * vx - ux * vz), cz = two * (ux * vy - uy * vx);
    px = P::Load(pf + kWx * Kf + kf) + (vx + pw * cx + (uy * cz - uz * cy));
    py = P::Load(pf + kWy * Kf + kf) + (vy + pw * cy + (uz * cx - ux * cz));
    pz = P::Load(pf + kWz * Kf + kf) + (vz + pw * cz + (ux * cy - uy * cx));
    if (kNeedRotation) {
      P qw, qx, qy, qz;
      Multiply(pw, ux, uy, uz, lw, lx, ly, lz, &qw, &qx, &qy, &qz);
      qw.Store(o + kQw * Kf + kf);
      qx.Store(o + kQx * Kf + kf);
      qy.Store(o + kQy * Kf + kf);
      qz.Store(o + kQz * Kf + kf);
    }
  } else if (kNeedRotation) {
    lw.Store(o + kQw * Kf + kf);
    lx.Store(o + kQx * Kf + kf);
    ly.Store(o + kQy * Kf + kf);
    lz.Store(o + kQz * Kf + kf);
  }
  px.Store(o + kWx * Kf + kf);
  py.Store(o + kWy * Kf + kf);
  pz.Store(o + kWz * Kf + kf);
  const P ex = px - P::Load(target + k), ey = (py - P::Load(target + K + k)) - P::Load(prog + k),
          ez = pz - P::Load(target + 2 * K + k);
  (P::Set(c.weight) * Sqrt(ex * ex + ey * ey + ez * ez)).Store(o + kTerm * Kf + kf);
}

// FK and weighted distance of joint j over frames [k0, k1), its parent's fields already computed.
// Templated on the per-joint decisions so the frame loop has no branch.
template <bool kHasParent, bool kNeedRotation, bool kRestIdentity>
void JointFrames(int j, int parent, int J, int K, int k0, int k1, const Eigen::Vector3d* t,
                 const Eigen::Quaterniond* q, const Eigen::Quaterniond& rest, double weight,
                 const double* target, const double* progression, double* fk) {
  double* o = fk + size_t(j) * kFkFields * K;
  const double* pf = fk + size_t(kHasParent ? parent : 0) * kFkFields * K;
  const JointConstants c{rest.w(), rest.x(), rest.y(), rest.z(), weight};
  const size_t t_row = size_t(J) * 3, q_row = size_t(J) * 4;
  const double* tv = t[size_t(k0) * J + j].data();
  const double* qv = q[size_t(k0) * J + j].coeffs().data();
  int k = k0;
#ifdef __SSE2__
  for (; k + 2 <= k1; k += 2, tv += 2 * t_row, qv += 2 * q_row)
    JointPack<Pack2, kHasParent, kNeedRotation, kRestIdentity>(k, K, k, K, tv, t_row, qv, q_row, c, pf, target,
                                                               progression, o);
#endif
  for (; k < k1; ++k, tv += t_row, qv += q_row)
    JointPack<Pack1, kHasParent, kNeedRotation, kRestIdentity>(k, K, k, K, tv, t_row, qv, q_row, c, pf, target,
                                                               progression, o);
}

// Frames per block of the stand-alone FK (FkDistance), whose results are only summed: a block's FK
// fields for every joint stay in L1 while the poses stream through once, frame-major.
constexpr int kBlock = 8;

// Like JointFrames, for frames [k0, k0 + n) (n <= kBlock) into a block buffer of kBlock frames a field.
template <bool kHasParent, bool kNeedRotation, bool kRestIdentity>
void JointBlock(int j, int parent, int J, int K, int k0, int n, const Eigen::Vector3d* t,
                const Eigen::Quaterniond* q, const Eigen::Quaterniond& rest, double weight, const double* target,
                const double* progression, double* block) {
  double* o = block + size_t(j) * kFkFields * kBlock;
  const double* pf = block + size_t(kHasParent ? parent : 0) * kFkFields * kBlock;
  const JointConstants c{rest.w(), rest.x(), rest.y(), rest.z(), weight};
  const size_t t_row = size_t(J) * 3, q_row = size_t(J) * 4;
  const double* tv = t[size_t(k0) * J + j].data();
  const double* qv = q[size_t(k0) * J + j].coeffs().data();
  int i = 0;
#ifdef __SSE2__
  for (; i + 2 <= n; i += 2, tv += 2 * t_row, qv += 2 * q_row)
    JointPack<Pack2, kHasParent, kNeedRotation, kRestIdentity>(k0 + i, K, i, kBlock, tv, t_row, qv, q_row, c, pf,
                                                               target, progression, o);
#endif
  for (; i < n; ++i, tv += t_row, qv += q_row)
    JointPack<Pack1, kHasParent, kNeedRotation, kRestIdentity>(k0 + i, K, i, kBlock, tv, t_row, qv, q_row, c, pf,
                                                               target, progression, o);
}

using JointFramesFn = void (*)(int, int, int, int, int, int, const Eigen::Vector3d*, const Eigen::Quaterniond*,
                               const Eigen::Quaterniond&, double, const double*, const double*, double*);

JointFramesFn SelectJointFrames(bool has_parent, bool need_rotation, bool rest_identity) {
  static const JointFramesFn table[8] = {
      JointFrames<false, false, false>, JointFrames<false, false, true>, JointFrames<false, true, false>,
      JointFrames<false, true, true>,   JointFrames<true, false, false>, JointFrames<true, false, true>,
      JointFrames<true, true, false>,   JointFrames<true, true, true>};
  return table[(has_parent ? 4 : 0) + (need_rotation ? 2 : 0) + (rest_identity ? 1 : 0)];
}

using JointBlockFn = void (*)(int, int, int, int, int, int, const Eigen::Vector3d*, const Eigen::Quaterniond*,
                              const Eigen::Quaterniond&, double, const double*, const double*, double*);

JointBlockFn SelectJointBlock(bool has_parent, bool need_rotation, bool rest_identity) {
  static const JointBlockFn table[8] = {
      JointBlock<false, false, false>, JointBlock<false, false, true>, JointBlock<false, true, false>,
      JointBlock<false, true, true>,   JointBlock<true, false, false>, JointBlock<true, false, true>,
      JointBlock<true, true, false>,   JointBlock<true, true, true>};
  return table[(has_parent ? 4 : 0) + (need_rotation ? 2 : 0) + (rest_identity ? 1 : 0)];
}

Eigen::Vector3d WorldPosition(const std::vector<double>& fk, int j, int k, int K) {
  const double* o = fk.data() + size_t(j) * kFkFields * K;
  return Eigen::Vector3d(o[kWx * K + k], o[kWy * K + k], o[kWz * K + k]);
}

}  // namespace

struct WalkObjective::Data {
  Skeleton skeleton;
  WalkRig rig;  // Points at `skeleton`; Data is never copied, only shared.
  CycleTarget target;
  std::vector<double> weights;
  std::vector<double> lower, upper;
  int frames = 0, joints = 0;
  std::vector<int> interval_frames[1 << kIntervalCount];  // By phase-interval mask.
  std::vector<FrameRange> interval_ranges[1 << kIntervalCount];  // The same frames as contiguous ranges.
  std::vector<FrameRange> all_ranges;
  std::vector<int> all_joints;
  // Per joint, for the FK loop: whether any joint hangs below it (leaves need no world rotation),
  // whether its rest rotation is the identity, and the target as structure-of-arrays over frames,
  // target_soa[(j * 3 + axis) * K + k].
  std::vector<uint8_t> has_children, rest_is_identity;
  std::vector<double> target_soa;
  std::vector<int> fk_joints[kAllGroups + 1];            // By joint-group mask: groups + subtrees.
  uint32_t groups_of[kParamCount] = {};
  uint32_t intervals_of[kParamCount] = {};
};

WalkObjective::WalkObjective(const Skeleton& skeleton, const RoleMap& roles, CycleTarget target,
                             std::vector<double> weights) {
  auto d = std::make_shared<Data>();
  d->skeleton = skeleton;
  d->rig = BuildWalkRig(d->skeleton, roles);
  const int J = d->skeleton.joint_count();
  const int K = target.frames_per_cycle;
  if (target.joint_count != J || target.positions.size() != size_t(K) * J)
    throw Error("walk objective: the cycle target has " + std::to_string(target.joint_count) +
                " joints, the skeleton " + std::to_string(J));
  if (K < 4) throw Error("walk objective: the cycle target has fewer than 4 frames");
  if (int(weights.size()) != J)
    throw Error("walk objective: " + std::to_string(weights.size()) + " joint weights for " + std::to_string(J) + " joints");
  d->target = std::move(target);
  d->weights = std::move(weights);
  d->frames = K;
  d->joints = J;
  for (const ParamSpec& p : ParamTable()) {
    d->lower.push_back(p.lower);
    d->upper.push_back(p.upper);
  }

  for (uint32_t mask = 0; mask < (1u << kIntervalCount); ++mask) {
    for (int i = 0; i < kIntervalCount; ++i) {
      if (!(mask & (1u << i))) continue;
      int first = 0, end = 0;
      IntervalFrames(i, K, &first, &end);
      for (int k = first; k < end; ++k) d->interval_frames[mask].push_back(k);
    }
    std::vector<int>& frames = d->interval_frames[mask];
    std::sort(frames.begin(), frames.end());
    for (size_t i = 0; i < frames.size(); ++i) {
      if (i == 0 || frames[i] != frames[i - 1] + 1) d->interval_ranges[mask].push_back({frames[i], frames[i]});
      d->interval_ranges[mask].back().end = frames[i] + 1;
    }
  }
  d->all_ranges.push_back({0, K});
  for (int j = 0; j < J; ++j) d->all_joints.push_back(j);
  d->has_children.assign(J, 0);
  d->rest_is_identity.assign(J, 1);
  for (int j = 0; j < J; ++j) {
    if (d->skeleton.parents[j] >= 0) d->has_children[d->skeleton.parents[j]] = 1;
    const Eigen::Quaterniond& r = d->skeleton.rest_rotations[j];
    d->rest_is_identity[j] = r.w() == 1.0 && r.x() == 0.0 && r.y() == 0.0 && r.z() == 0.0;
  }
  d->target_soa.resize(size_t(K) * J * 3);
  for (int j = 0; j < J; ++j)
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < K; ++k) d->target_soa[(size_t(j) * 3 + a) * K + k] = d->target.positions[size_t(k) * J + j][a];
  // A group's joints and everything below them, in index order (parents before children).
  const std::vector<int>& parents = d->skeleton.parents;
  for (uint32_t mask = 0; mask <= kAllGroups; ++mask) {
    std::vector<char> marked(J, 0);
    for (int b = 0; b < 6; ++b)
      if (mask & (1u << b))
        for (int j : d->rig.group_joints[b]) marked[j] = 1;
    if (mask & kGroupRoot)
      for (int j = 0; j <= std::max(0, d->rig.roles.pelvis); ++j) marked[j] = 1;
    for (int j = 0; j < J; ++j)
      if (!marked[j] && parents[j] >= 0 && marked[parents[j]]) marked[j] = 1;
    for (int j = 0; j < J; ++j)
      if (marked[j]) d->fk_joints[mask].push_back(j);
  }
  for (int p = 0; p < kParamCount; ++p) {
    const ParamInfluence inf = Influence(p);
    d->groups_of[p] = inf.groups & kAllGroups;
    d->intervals_of[p] = inf.phase_intervals & ((1u << kIntervalCount) - 1);
  }
  // The step length also moves the walking frame's progression, which every joint is measured in.
  d->groups_of[kStepLength] = kAllGroups;
  d->intervals_of[kStepLength] = (1u << kIntervalCount) - 1;
  data_ = std::move(d);

  for (Buffers* b : {&cur_, &prop_}) {
    b->t.assign(size_t(K) * J, Eigen::Vector3d::Zero());
    b->q.assign(size_t(K) * J, Eigen::Quaterniond::Identity());
    b->fk.assign(size_t(K) * J * kFkFields, 0.0);
    b->frame_sum.assign(K, 0.0);
    b->progression.assign(K, 0.0);
  }
  pending_indices_.reserve(16);
  Reset(DefaultParams());
}

const std::vector<double>& WalkObjective::lower() const { return data_->lower; }
const std::vector<double>& WalkObjective::upper() const { return data_->upper; }
const CycleTarget& WalkObjective::target() const { return data_->target; }
const Skeleton& WalkObjective::skeleton() const { return data_->skeleton; }
const std::vector<double>& WalkObjective::weights() const { return data_->weights; }
int WalkObjective::frames_per_cycle() const { return data_->frames; }
int WalkObjective::joint_count() const { return data_->joints; }

std::unique_ptr<IncrementalObjective> WalkObjective::Clone() const {
  return std::make_unique<WalkObjective>(*this);
}

double WalkObjective::StepLengthMetres(const std::vector<double>& x) const {
  return x[kStepLength] * data_->rig.leg_length_m;
}

void WalkObjective::UpdateFrames(const std::vector<FrameRange>& ranges, const std::vector<int>& joints,
                                 double step_length_m, Buffers* b) const {
  const Data& d = *data_;
  const int J = d.joints, K = d.frames;
  const int* parents = d.skeleton.parents.data();
  double* progression = b->progression.data();
  for (const FrameRange& r : ranges)
    for (int k = r.first; k < r.end; ++k) progression[k] = 2.0 * step_length_m * double(k) / double(K);
  // Joint-major: each joint's frames are independent of one another, its parent's are already done.
  for (int j : joints) {
    const int p = parents[j];
    const JointFramesFn fn = SelectJointFrames(p >= 0, d.has_children[j], d.rest_is_identity[j]);
    const double* target = d.target_soa.data() + size_t(j) * 3 * K;
    for (const FrameRange& r : ranges)
      fn(j, p, J, K, r.first, r.end, b->t.data(), b->q.data(), d.skeleton.rest_rotations[j], d.weights[j], target,
         progression, b->fk.data());
  }
  // Frame sums over every joint in index order, as a frame-by-frame loop would add them.
  double* sum = b->frame_sum.data();
  for (const FrameRange& r : ranges) {
    for (int k = r.first; k < r.end; ++k) sum[k] = 0.0;
    for (int j = 0; j < J; ++j) {
      const double* term = b->fk.data() + (size_t(j) * kFkFields + kTerm) * K;
      for (int k = r.first; k < r.end; ++k) sum[k] += term[k];
    }
  }
}

void WalkObjective::FullEvaluate(const std::vector<double>& x, Buffers* b) const {
  const Data& d = *data_;
  WalkPoseJob job;
  job.rig = &d.rig;
  job.params = x.data();
  job.frames_per_cycle = d.frames;
  job.groups = kAllGroups;
  job.output_frames = d.frames;
  job.out_translations = b->t.data();
  job.out_rotations = b->q.data();
  if (!job.Run()) throw Error("walk objective: the walk procedure rejected its input");
  const double L = StepLengthMetres(x);
  UpdateFrames(d.all_ranges, d.all_joints, L, b);
}

double WalkObjective::Reset(const std::vector<double>& x) {
  ValidateParams(x.data(), int(x.size()), "walk objective");
  x_ = x;
  xp_ = x;
  FullEvaluate(x_, &cur_);
  prop_ = cur_;
  pending_ = false;
  total_ = 0.0;
  for (double s : cur_.frame_sum) total_ += s;
  return total_;
}

double WalkObjective::Evaluate(const std::vector<double>& x) const {
  ValidateParams(x.data(), int(x.size()), "walk objective");
  Buffers scratch = cur_;
  FullEvaluate(x, &scratch);
  double total = 0.0;
  for (double s : scratch.frame_sum) total += s;
  return total;
}

// Copies the pending frames and joints of `from` into `to`.
void WalkObjective::CopyPending(const Buffers& from, Buffers* to) const {
  const int J = data_->joints, K = data_->frames;
  for (int k : *pending_frames_) {
    const size_t base = size_t(k) * J;
    for (int j : *pending_joints_) {
      to->t[base + j] = from.t[base + j];
      to->q[base + j] = from.q[base + j];
    }
  }
  for (const FrameRange& r : *pending_ranges_) {
    const size_t n = size_t(r.end - r.first) * sizeof(double);
    for (int j : *pending_joints_) {
      // A leaf's world rotation is never computed (nothing reads it), so only its position and term move.
      const bool rotation = data_->has_children[j] != 0;
      for (int f = 0; f < kFkFields; ++f) {
        if (!rotation && f >= kQw && f <= kQz) continue;
        const size_t at = (size_t(j) * kFkFields + f) * K + r.first;
        std::memcpy(to->fk.data() + at, from.fk.data() + at, n);
      }
    }
    std::memcpy(to->frame_sum.data() + r.first, from.frame_sum.data() + r.first, n);
  }
}

void WalkObjective::RestorePending() {
  if (!pending_) return;
  CopyPending(cur_, &prop_);
  for (int i : pending_indices_) xp_[i] = x_[i];
  pending_ = false;
}

double WalkObjective::Propose(const int* indices, const double* values, int count) {
  RestorePending();
  const Data& d = *data_;
  uint32_t groups = 0, intervals = 0;
  pending_indices_.clear();
  for (int c = 0; c < count; ++c) {
    const int i = indices[c];
    xp_[i] = values[c];
    pending_indices_.push_back(i);
    groups |= d.groups_of[i];
    intervals |= d.intervals_of[i];
  }
  pending_ = true;
  pending_frames_ = &d.interval_frames[groups ? intervals : 0];
  pending_ranges_ = &d.interval_ranges[groups ? intervals : 0];
  pending_joints_ = &d.fk_joints[groups];
  if (!pending_frames_->empty() && !pending_joints_->empty()) {
    WalkPoseJob job;
    job.rig = &d.rig;
    job.params = xp_.data();
    job.frames_per_cycle = d.frames;
    job.frames = pending_frames_->data();
    job.frame_count = int(pending_frames_->size());
    job.groups = groups;
    job.output_frames = d.frames;
    job.out_translations = prop_.t.data();
    job.out_rotations = prop_.q.data();
    if (!job.Run()) throw Error("walk objective: the walk procedure rejected a proposal (a value out of bounds?)");
    const double L = StepLengthMetres(xp_);
    UpdateFrames(*pending_ranges_, *pending_joints_, L, &prop_);
  }
  prop_total_ = 0.0;
  for (double s : prop_.frame_sum) prop_total_ += s;
  return prop_total_;
}

void WalkObjective::Accept() {
  if (!pending_) return;
  CopyPending(prop_, &cur_);
  for (int i : pending_indices_) x_[i] = xp_[i];
  total_ = prop_total_;
  pending_ = false;
}

FitReport WalkObjective::Report() const {
  const Data& d = *data_;
  const int J = d.joints, K = d.frames;
  const double L = StepLengthMetres(x_);
  FitReport r;
  r.objective = total_;
  r.joint_errors_m.assign(J, 0.0);
  double sum = 0.0;
  for (int k = 0; k < K; ++k) {
    const double progression = 2.0 * L * double(k) / double(K);
    for (int j = 0; j < J; ++j) {
      Eigen::Vector3d e = WorldPosition(cur_.fk, j, k, K) - d.target.positions[size_t(k) * J + j];
      e.y() -= progression;
      const double dist = e.norm();
      sum += dist;
      r.joint_errors_m[j] += dist;
      r.peak_error_m = std::max(r.peak_error_m, dist);
    }
  }
  r.mpjpe_m = sum / double(size_t(K) * J);
  for (int j = 0; j < J; ++j) {
    r.joint_errors_m[j] /= double(K);
    if (r.worst_joint < 0 || r.joint_errors_m[j] > r.max_joint_error_m) {
      r.max_joint_error_m = r.joint_errors_m[j];
      r.worst_joint = j;
    }
  }
  return r;
}

std::vector<Eigen::Vector3d> WalkObjective::ProcedurePositions() const {
  const Data& d = *data_;
  const double L = StepLengthMetres(x_);
  std::vector<Eigen::Vector3d> out(size_t(d.frames) * d.joints);
  for (int k = 0; k < d.frames; ++k)
    for (int j = 0; j < d.joints; ++j) {
      out[size_t(k) * d.joints + j] = WorldPosition(cur_.fk, j, k, d.frames);
      out[size_t(k) * d.joints + j].y() -= 2.0 * L * double(k) / double(d.frames);
    }
  return out;
}

double WalkObjective::FkDistance(const Eigen::Vector3d* local_translations, const Eigen::Quaterniond* local_rotations,
                                 double step_length_m) const {
  const Data& d = *data_;
  const int J = d.joints, K = d.frames;
  // The same arithmetic as an evaluation, a block of frames at a time (nothing is cached). Scratch per
  // thread, allocated once: this is const and may run on several threads at a time.
  thread_local std::vector<double> block, progression, sum;
  block.resize(size_t(J) * kFkFields * kBlock);
  progression.resize(K);
  sum.resize(K);
  const int* parents = d.skeleton.parents.data();
  for (int k = 0; k < K; ++k) progression[k] = 2.0 * step_length_m * double(k) / double(K);
  for (int k0 = 0; k0 < K; k0 += kBlock) {
    const int n = std::min(kBlock, K - k0);
    for (int j = 0; j < J; ++j) {
      const int p = parents[j];
      SelectJointBlock(p >= 0, d.has_children[j], d.rest_is_identity[j])(
          j, p, J, K, k0, n, local_translations, local_rotations, d.skeleton.rest_rotations[j], d.weights[j],
          d.target_soa.data() + size_t(j) * 3 * K, progression.data(), block.data());
    }
    // Frame sums in joint order, as UpdateFrames adds them.
    for (int i = 0; i < n; ++i) sum[k0 + i] = 0.0;
    for (int j = 0; j < J; ++j) {
      const double* term = block.data() + (size_t(j) * kFkFields + kTerm) * kBlock;
      for (int i = 0; i < n; ++i) sum[k0 + i] += term[i];
    }
  }
  double total = 0.0;
  for (int k = 0; k < K; ++k) total += sum[k];
  return total;
}

}  // namespace walktune
