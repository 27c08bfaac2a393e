#include "walktune/objective/walk_objective.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "../procedure/walk_frame.h"
#include "fk_kernel.h"
#include "walktune/error.h"

namespace walktune {
namespace {

using objective_internal::BestFkKernel;
using objective_internal::FkKernel;
using objective_internal::FkKernelOfWidth;
using objective_internal::FkStride;
using objective_internal::kFkFields;
using objective_internal::kQw;
using objective_internal::kQz;
using objective_internal::kTerm;
using objective_internal::kWx;
using objective_internal::kWy;
using objective_internal::kWz;

static_assert(int(objective_internal::kPx) == kPoseTx && int(objective_internal::kPw) == kPoseQw &&
                  int(objective_internal::kPqz) == kPoseQz && int(objective_internal::kPoseFields) == kPoseFieldCount,
              "the FK reads the pose job's joint-major fields as they are");

Eigen::Vector3d WorldPosition(const double* fk, int j, int k, int S) {
  const double* o = fk + size_t(j) * kFkFields * S;
  return Eigen::Vector3d(o[kWx * S + k], o[kWy * S + k], o[kWz * S + k]);
}

// Frame-major Eigen poses into the joint-major fields of stride S.
void ToFields(const Eigen::Vector3d* t, const Eigen::Quaterniond* q, int K, int J, int S, double* pose) {
  for (int k = 0; k < K; ++k)
    for (int j = 0; j < J; ++j) {
      const Eigen::Vector3d& v = t[size_t(k) * J + j];
      const Eigen::Quaterniond& r = q[size_t(k) * J + j];
      double* o = pose + size_t(j) * kPoseFieldCount * S + k;
      o[kPoseTx * S] = v.x(), o[kPoseTy * S] = v.y(), o[kPoseTz * S] = v.z();
      o[kPoseQw * S] = r.w(), o[kPoseQx * S] = r.x(), o[kPoseQy * S] = r.y(), o[kPoseQz * S] = r.z();
    }
}

}  // namespace

struct WalkObjective::Data {
  Skeleton skeleton;
  WalkRig rig;  // Points at `skeleton`; Data is never copied, only shared.
  CycleTarget target;
  std::vector<double> weights;
  std::vector<double> lower, upper;
  int frames = 0, joints = 0;
  int stride = 0;  // Field stride S of every buffer: K rounded up to whole FK registers.
  std::vector<int> interval_frames[1 << kIntervalCount];  // By phase-interval mask.
  std::vector<FrameRange> interval_ranges[1 << kIntervalCount];  // The same frames as contiguous ranges.
  // The same ranges widened to whole FK registers (within the cycle), what a proposal's FK runs over:
  // the frames a register adds hold the poses they were computed from, so their FK comes out as it is.
  std::vector<FrameRange> fk_ranges[1 << kIntervalCount];
  std::vector<FrameRange> all_ranges;
  std::vector<int> all_joints;
  // Per joint, for the FK loop: whether any joint hangs below it (leaves need no world rotation),
  // whether its rest rotation is the identity, and the target as structure-of-arrays over frames,
  // target_soa[(j * 3 + axis) * S + k].
  std::vector<uint8_t> has_children, rest_is_identity;
  AlignedDoubles target_soa;
  // The same, as the FK kernel reads it (model points into this Data).
  std::vector<uint8_t> fk_flags;
  std::vector<double> fk_rest;
  objective_internal::FkModel model;
  std::vector<int> fk_joints[kAllGroups + 1];            // By joint-group mask: groups + subtrees.
  // By joint-group mask: the joints whose local poses the pose job writes (the groups' own; every
  // joint for all groups), the only ones whose pose fields a proposal changes.
  std::vector<int> pose_joints[kAllGroups + 1];
  // The same two sets as flags per joint, [mask][joint].
  std::vector<uint8_t> in_fk_joints[kAllGroups + 1], in_pose_joints[kAllGroups + 1];
  // Per parameter, what a proposal re-evaluates (Influence()): joint groups, phase intervals and the
  // channels to resample.
  uint32_t groups_of[kParamCount] = {};
  uint32_t intervals_of[kParamCount] = {};
  uint32_t channels_of[kParamCount] = {};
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
  d->stride = FkStride(K);
  const int S = d->stride;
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
    for (const FrameRange& r : d->interval_ranges[mask]) {
      const int w = objective_internal::kFkMaxWidth;
      const FrameRange wide = {r.first / w * w, std::min(K, (r.end + w - 1) / w * w)};
      std::vector<FrameRange>& out = d->fk_ranges[mask];
      if (!out.empty() && wide.first <= out.back().end)
        out.back().end = std::max(out.back().end, wide.end);
      else
        out.push_back(wide);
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
  d->target_soa.assign(size_t(S) * J * 3, 0.0);
  for (int j = 0; j < J; ++j)
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < K; ++k) d->target_soa[(size_t(j) * 3 + a) * S + k] = d->target.positions[size_t(k) * J + j][a];
  for (int j = 0; j < J; ++j) {
    const Eigen::Quaterniond& r = d->skeleton.rest_rotations[j];
    d->fk_flags.push_back(uint8_t((d->skeleton.parents[j] >= 0 ? objective_internal::kFkHasParent : 0) |
                                  (d->has_children[j] ? objective_internal::kFkNeedRotation : 0) |
                                  (d->rest_is_identity[j] ? objective_internal::kFkRestIdentity : 0)));
    d->fk_rest.insert(d->fk_rest.end(), {r.w(), r.x(), r.y(), r.z()});
  }
  d->model.joints = J;
  d->model.frames = K;
  d->model.stride = S;
  d->model.parents = d->skeleton.parents.data();
  d->model.flags = d->fk_flags.data();
  d->model.rest = d->fk_rest.data();
  d->model.weights = d->weights.data();
  d->model.target = d->target_soa.data();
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
    for (int j = 0; j < J; ++j)
      if (mask == kAllGroups || (d->rig.group[j] & mask)) d->pose_joints[mask].push_back(j);
    d->in_fk_joints[mask].assign(J, 0);
    d->in_pose_joints[mask].assign(J, 0);
    for (int j : d->fk_joints[mask]) d->in_fk_joints[mask][j] = 1;
    for (int j : d->pose_joints[mask]) d->in_pose_joints[mask][j] = 1;
  }
  for (int p = 0; p < kParamCount; ++p) {
    const ParamInfluence inf = Influence(p);
    d->groups_of[p] = inf.groups & kAllGroups;
    d->intervals_of[p] = inf.phase_intervals & ((1u << kIntervalCount) - 1);
    d->channels_of[p] = inf.channels;
  }
  // The step length also moves the walking frame's progression, which every joint is measured in.
  d->groups_of[kStepLength] = kAllGroups;
  d->intervals_of[kStepLength] = (1u << kIntervalCount) - 1;
  lower_ = d->lower;
  upper_ = d->upper;
  data_ = std::move(d);
  fk_ = &BestFkKernel();

  for (Buffers* b : {&cur_, &prop_}) {
    b->pose.assign(size_t(S) * J * kPoseFieldCount, 0.0);
    b->fk.assign(size_t(S) * J * kFkFields, 0.0);
    b->frame_sum.assign(K, 0.0);
    b->progression.assign(S, 0.0);
    b->channels.assign(K, WalkChannelSamples{});
    b->targets.resize(size_t(K));
  }
  pending_indices_.reserve(16);
  Reset(DefaultParams());
}

WalkObjective::WalkObjective(const WalkObjective&) = default;
WalkObjective::~WalkObjective() = default;

const std::vector<double>& WalkObjective::lower() const { return lower_; }
const std::vector<double>& WalkObjective::upper() const { return upper_; }

void WalkObjective::Hold(int index, double value) {
  const ParamSpec& p = Param(index);
  if (!(value >= p.lower && value <= p.upper))
    throw Error(std::string("hold: parameter '") + p.name + "' = " + std::to_string(value) +
                " is outside its bounds [" + std::to_string(p.lower) + ", " + std::to_string(p.upper) + "]");
  lower_[size_t(index)] = upper_[size_t(index)] = value;
  std::vector<double> x = x_;
  x[size_t(index)] = value;
  Reset(x);
}
const CycleTarget& WalkObjective::target() const { return data_->target; }
const Skeleton& WalkObjective::skeleton() const { return data_->skeleton; }
const std::vector<double>& WalkObjective::weights() const { return data_->weights; }
int WalkObjective::frames_per_cycle() const { return data_->frames; }
int WalkObjective::joint_count() const { return data_->joints; }

std::unique_ptr<IncrementalObjective> WalkObjective::Clone() const {
  return std::make_unique<WalkObjective>(*this);
}

std::vector<int> WalkObjective::SupportedFkWidths() {
  std::vector<int> widths;
  for (int width : {1, 2, 4, 8})
    if (FkKernelOfWidth(width)) widths.push_back(width);
  return widths;
}

void WalkObjective::SetFkWidth(int width) {
  const FkKernel* k = FkKernelOfWidth(width);
  if (!k) throw Error("walk objective: this build or CPU has no FK kernel " + std::to_string(width) + " doubles wide");
  fk_ = k;
}

int WalkObjective::fk_width() const { return fk_->width; }

double WalkObjective::StepLengthMetres(const std::vector<double>& x) const {
  return x[kStepLength] * data_->rig.leg_length_m;
}

void WalkObjective::UpdateFrames(const std::vector<FrameRange>& ranges, const std::vector<int>& joints,
                                 double step_length_m, Buffers* b) const {
  const Data& d = *data_;
  const int J = d.joints, K = d.frames;
  double* progression = b->progression.data();
  for (const FrameRange& r : ranges)
    for (int k = r.first; k < r.end; ++k) progression[k] = 2.0 * step_length_m * double(k) / double(K);
  for (const FrameRange& r : ranges)
    fk_->update_range(d.model, b->pose.data(), joints.data(), int(joints.size()), r.first, r.end, progression,
                      b->fk.data());
  // Frame sums over every joint in index order, as a frame-by-frame loop would add them.
  double* sum = b->frame_sum.data();
  for (const FrameRange& r : ranges) {
    for (int k = r.first; k < r.end; ++k) sum[k] = 0.0;
    for (int j = 0; j < J; ++j) {
      const double* term = b->fk.data() + (size_t(j) * kFkFields + kTerm) * d.stride;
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
  job.out_fields = b->pose.data();
  job.field_stride = d.stride;
  job.channel_cache = b->channels.data();
  job.target_cache = b->targets.data();
  job.replan = true;
  if (!job.Run()) throw Error("walk objective: the walk procedure rejected its input");
  const double L = StepLengthMetres(x);
  UpdateFrames(d.all_ranges, d.all_joints, L, b);
}

double WalkObjective::Reset(const std::vector<double>& x) {
  ValidateParams(x.data(), int(x.size()), "walk objective");
  x_ = x;
  xp_ = x;
  FullEvaluate(x_, &cur_);
  // prop_ catches up with cur_ when the next proposal is made, and then only outside what that
  // proposal overwrites: a run of full evaluations (a peer optimiser's, a fit report's) copies nothing.
  prop_stale_ = true;
  dirty_ = Region{};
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

// Copies `region` of `from` into `to`: its frames' caches and frame sums, the local poses
// of the joints the pose job wrote and the FK of their subtrees; except the fields of `skip`, which the
// caller is about to overwrite (a proposal writes every pose and FK field of its region, reading only
// the caches of its frames and the FK and poses outside it). The joints' fields are copied in whole
// aligned blocks of kFkMaxWidth frames around each range: outside the region both buffers hold the
// same values (a proposal writes only inside it), so the frames a block adds change nothing, and
// fixed-size blocks copy without a call per field and range.
void WalkObjective::CopyRegion(const Buffers& from, Buffers* to, Region region, Region skip) const {
  const Data& d = *data_;
  const size_t S = size_t(d.stride);
  constexpr size_t kBlock = size_t(objective_internal::kFkMaxWidth);
  auto copy_blocks = [&](const double* src, double* dst, const std::vector<FrameRange>& ranges) {
    for (const FrameRange& r : ranges) {
      const size_t first = size_t(r.first) / kBlock * kBlock;
      const size_t end = (size_t(r.end) + kBlock - 1) / kBlock * kBlock;
      for (size_t at = first; at < end; at += kBlock) std::memcpy(dst + at, src + at, kBlock * sizeof(double));
    }
  };
  const std::vector<FrameRange>& all = d.interval_ranges[region.intervals];
  const std::vector<FrameRange>& outside = d.interval_ranges[region.intervals & ~skip.intervals];
  const uint8_t* skip_pose = d.in_pose_joints[skip.groups].data();
  const uint8_t* skip_fk = d.in_fk_joints[skip.groups].data();
  for (int j : d.pose_joints[region.groups]) {
    const std::vector<FrameRange>& ranges = skip_pose[j] ? outside : all;
    const double* pose_from = from.pose.data() + size_t(j) * kPoseFieldCount * S;
    double* pose_to = to->pose.data() + size_t(j) * kPoseFieldCount * S;
    for (int f = 0; f < kPoseFieldCount; ++f) copy_blocks(pose_from + f * S, pose_to + f * S, ranges);
  }
  for (int j : d.fk_joints[region.groups]) {
    const std::vector<FrameRange>& ranges = skip_fk[j] ? outside : all;
    // A leaf's world rotation is never computed (nothing reads it), so only its position and term move.
    const bool rotation = d.has_children[j] != 0;
    const double* fk_from = from.fk.data() + size_t(j) * kFkFields * S;
    double* fk_to = to->fk.data() + size_t(j) * kFkFields * S;
    for (int f = 0; f < kFkFields; ++f) {
      if (!rotation && f >= kQw && f <= kQz) continue;
      copy_blocks(fk_from + f * S, fk_to + f * S, ranges);
    }
  }
  for (const FrameRange& r : all) {
    const size_t n = size_t(r.end - r.first);
    std::memcpy(to->frame_sum.data() + r.first, from.frame_sum.data() + r.first, n * sizeof(double));
    std::memcpy(to->channels.data() + r.first, from.channels.data() + r.first, n * sizeof(WalkChannelSamples));
    std::copy(from.targets.begin() + r.first, from.targets.begin() + r.end, to->targets.begin() + r.first);
  }
}

// Brings prop_ up to date with cur_ before a proposal, except where `next` (the region of the proposal
// about to be made) overwrites it anyway.
void WalkObjective::SyncProposalBuffers(Region next) {
  const Data& d = *data_;
  if (prop_stale_) {
    // Every frame and joint (FK subtrees of all groups are all joints below the root; a skeleton with
    // joints outside them is copied whole).
    if (int(d.fk_joints[kAllGroups].size()) == d.joints)
      CopyRegion(cur_, &prop_, Region{(1u << kIntervalCount) - 1, kAllGroups}, next);
    else
      prop_ = cur_;
    prop_stale_ = false;
  } else if (dirty_.groups) {
    CopyRegion(cur_, &prop_, dirty_, next);
  }
  dirty_ = Region{};
  for (int i : pending_indices_) xp_[i] = x_[i];
  pending_ = false;
}

// A proposal recomputes the union of its parameters' groups on the union of their intervals. Finer
// sets (a sided channel's timing moves only the left limb in its interval and the right one half a
// cycle later) would be cheaper still, but they leave different last bits in the joints they skip
// (a limb's local pose recomputed under a moved trunk), which would change every annealing path.
double WalkObjective::Propose(const int* indices, const double* values, int count) {
  const Data& d = *data_;
  uint32_t groups = 0, intervals = 0, channels = 0;
  for (int c = 0; c < count; ++c) {
    const int i = indices[c];
    groups |= d.groups_of[i];
    intervals |= d.intervals_of[i];
    channels |= d.channels_of[i];
  }
  // The frames and joints this proposal recomputes; none when either set is empty.
  Region region;
  if (groups && intervals && !d.fk_joints[groups].empty()) region = {intervals, groups};
  SyncProposalBuffers(region);
  pending_indices_.clear();
  for (int c = 0; c < count; ++c) {
    xp_[indices[c]] = values[c];
    pending_indices_.push_back(indices[c]);
  }
  pending_ = true;
  dirty_ = region;
  if (region.groups) {
    const std::vector<int>& frames = d.interval_frames[region.intervals];
    WalkPoseJob job;
    job.rig = &d.rig;
    job.params = xp_.data();
    job.frames_per_cycle = d.frames;
    job.frames = frames.data();
    job.frame_count = int(frames.size());
    job.groups = groups;
    job.output_frames = d.frames;
    job.out_fields = prop_.pose.data();
    job.field_stride = d.stride;
    job.channel_cache = prop_.channels.data();
    job.resample_channels = channels;
    job.target_cache = prop_.targets.data();
    // The plan reads a few parameters directly, the others only through the channels resampled.
    job.replan = false;
    for (int i : pending_indices_) job.replan |= PlanReadsParam(i);
    if (!job.Run()) throw Error("walk objective: the walk procedure rejected a proposal (a value out of bounds?)");
    const double L = StepLengthMetres(xp_);
    UpdateFrames(d.fk_ranges[region.intervals], d.fk_joints[region.groups], L, &prop_);
  }
  prop_total_ = 0.0;
  for (double s : prop_.frame_sum) prop_total_ += s;
  return prop_total_;
}

void WalkObjective::Accept() {
  if (!pending_) return;
  // The buffers trade places: prop_ keeps the state before the move, which differs from the new one
  // only in the proposal's region (dirty_, brought up to date by the next proposal).
  std::swap(cur_, prop_);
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
  const std::vector<char> body = BodyJoints(d.skeleton.parents, d.rig.roles);
  int body_count = 0;
  for (char b : body) body_count += b;
  double sum = 0.0;
  for (int k = 0; k < K; ++k) {
    const double progression = 2.0 * L * double(k) / double(K);
    for (int j = 0; j < J; ++j) {
      Eigen::Vector3d e = WorldPosition(cur_.fk.data(), j, k, d.stride) - d.target.positions[size_t(k) * J + j];
      e.y() -= progression;
      const double dist = e.norm();
      r.joint_errors_m[j] += dist;
      if (!body[j]) continue;
      sum += dist;
      r.peak_error_m = std::max(r.peak_error_m, dist);
    }
  }
  r.mpjpe_m = sum / double(size_t(K) * body_count);
  for (int j = 0; j < J; ++j) {
    r.joint_errors_m[j] /= double(K);
    if (body[j] && (r.worst_joint < 0 || r.joint_errors_m[j] > r.max_joint_error_m)) {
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
      out[size_t(k) * d.joints + j] = WorldPosition(cur_.fk.data(), j, k, d.stride);
      out[size_t(k) * d.joints + j].y() -= 2.0 * L * double(k) / double(d.frames);
    }
  return out;
}

std::vector<Eigen::Vector3d> WalkObjective::local_translations() const {
  const Data& d = *data_;
  const size_t S = size_t(d.stride);
  std::vector<Eigen::Vector3d> out(size_t(d.frames) * d.joints);
  for (int k = 0; k < d.frames; ++k)
    for (int j = 0; j < d.joints; ++j) {
      const double* a = cur_.pose.data() + size_t(j) * kPoseFieldCount * S + k;
      out[size_t(k) * d.joints + j] = Eigen::Vector3d(a[kPoseTx * S], a[kPoseTy * S], a[kPoseTz * S]);
    }
  return out;
}

std::vector<Eigen::Quaterniond> WalkObjective::local_rotations() const {
  const Data& d = *data_;
  const size_t S = size_t(d.stride);
  std::vector<Eigen::Quaterniond> out(size_t(d.frames) * d.joints);
  for (int k = 0; k < d.frames; ++k)
    for (int j = 0; j < d.joints; ++j) {
      const double* a = cur_.pose.data() + size_t(j) * kPoseFieldCount * S + k;
      out[size_t(k) * d.joints + j] = Eigen::Quaterniond(a[kPoseQw * S], a[kPoseQx * S], a[kPoseQy * S], a[kPoseQz * S]);
    }
  return out;
}

// Scratch of a stand-alone FK pass, per thread and allocated once: FkDistance is const and may run
// on several threads at a time.
struct WalkObjective::FkScratch {
  AlignedDoubles pose, fk, progression;
  std::vector<double> sum;
};

double WalkObjective::FkDistanceOfState(double step_length_m) const {
  const Data& d = *data_;
  const int J = d.joints, K = d.frames, S = d.stride;
  thread_local FkScratch scratch;
  scratch.fk.resize(size_t(S) * J * kFkFields);
  scratch.progression.resize(S);
  scratch.sum.resize(K);
  for (int k = 0; k < K; ++k) scratch.progression[k] = 2.0 * step_length_m * double(k) / double(K);
  fk_->frame_sums(d.model, cur_.pose.data(), scratch.progression.data(), scratch.fk.data(), scratch.sum.data());
  double total = 0.0;
  for (int k = 0; k < K; ++k) total += scratch.sum[k];
  return total;
}

double WalkObjective::FkDistance(const Eigen::Vector3d* local_translations, const Eigen::Quaterniond* local_rotations,
                                 double step_length_m) const {
  const Data& d = *data_;
  const int J = d.joints, K = d.frames, S = d.stride;
  thread_local FkScratch scratch;
  scratch.pose.resize(size_t(S) * J * kPoseFieldCount);
  scratch.fk.resize(size_t(S) * J * kFkFields);
  scratch.progression.resize(S);
  scratch.sum.resize(K);
  ToFields(local_translations, local_rotations, K, J, S, scratch.pose.data());
  for (int k = 0; k < K; ++k) scratch.progression[k] = 2.0 * step_length_m * double(k) / double(K);
  fk_->frame_sums(d.model, scratch.pose.data(), scratch.progression.data(), scratch.fk.data(), scratch.sum.data());
  double total = 0.0;
  for (int k = 0; k < K; ++k) total += scratch.sum[k];
  return total;
}

}  // namespace walktune
