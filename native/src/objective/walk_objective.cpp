#include "walktune/objective/walk_objective.h"

#include <algorithm>
#include <cmath>

#include "walktune/error.h"

namespace walktune {

struct WalkObjective::Data {
  Skeleton skeleton;
  WalkRig rig;  // Points at `skeleton`; Data is never copied, only shared.
  CycleTarget target;
  std::vector<double> weights;
  std::vector<double> lower, upper;
  bool rest_identity = true;
  int frames = 0, joints = 0;
  std::vector<int> all_frames;
  std::vector<int> interval_frames[1 << kIntervalCount];  // By phase-interval mask.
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
  for (const Eigen::Quaterniond& r : d->skeleton.rest_rotations)
    d->rest_identity &= r.w() == 1.0 && r.x() == 0.0 && r.y() == 0.0 && r.z() == 0.0;

  for (int k = 0; k < K; ++k) d->all_frames.push_back(k);
  for (uint32_t mask = 0; mask < (1u << kIntervalCount); ++mask) {
    for (int i = 0; i < kIntervalCount; ++i) {
      if (!(mask & (1u << i))) continue;
      int first = 0, end = 0;
      IntervalFrames(i, K, &first, &end);
      for (int k = first; k < end; ++k) d->interval_frames[mask].push_back(k);
    }
    std::sort(d->interval_frames[mask].begin(), d->interval_frames[mask].end());
  }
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
    b->wp.assign(size_t(K) * J, Eigen::Vector3d::Zero());
    b->wq.assign(size_t(K) * J, Eigen::Quaterniond::Identity());
    b->term.assign(size_t(K) * J, 0.0);
    b->frame_sum.assign(K, 0.0);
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

void WalkObjective::UpdateFrame(int frame, const std::vector<int>& joints, double step_length_m, Buffers* b) const {
  const Data& d = *data_;
  const int J = d.joints;
  const size_t base = size_t(frame) * J;
  const double progression = 2.0 * step_length_m * double(frame) / double(d.frames);
  const int* parents = d.skeleton.parents.data();
  const Eigen::Vector3d* t = b->t.data() + base;
  const Eigen::Quaterniond* q = b->q.data() + base;
  Eigen::Vector3d* wp = b->wp.data() + base;
  Eigen::Quaterniond* wq = b->wq.data() + base;
  double* term = b->term.data() + base;
  const Eigen::Vector3d* target = d.target.positions.data() + base;
  for (int j : joints) {
    const int p = parents[j];
    const Eigen::Quaterniond local = d.rest_identity ? q[j] : d.skeleton.rest_rotations[j] * q[j];
    if (p < 0) {
      wq[j] = local;
      wp[j] = t[j];
    } else {
      wq[j] = wq[p] * local;
      wp[j] = wp[p] + wq[p] * t[j];
    }
    Eigen::Vector3d e = wp[j] - target[j];
    e.y() -= progression;
    term[j] = d.weights[j] * e.norm();
  }
  double s = 0.0;
  for (int j = 0; j < J; ++j) s += term[j];
  b->frame_sum[frame] = s;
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
  for (int k = 0; k < d.frames; ++k) UpdateFrame(k, d.fk_joints[kAllGroups], L, b);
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

void WalkObjective::RestorePending() {
  if (!pending_) return;
  const int J = data_->joints;
  for (int k : *pending_frames_) {
    const size_t base = size_t(k) * J;
    for (int j : *pending_joints_) {
      const size_t i = base + j;
      prop_.t[i] = cur_.t[i];
      prop_.q[i] = cur_.q[i];
      prop_.wp[i] = cur_.wp[i];
      prop_.wq[i] = cur_.wq[i];
      prop_.term[i] = cur_.term[i];
    }
    prop_.frame_sum[k] = cur_.frame_sum[k];
  }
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
    for (int k : *pending_frames_) UpdateFrame(k, *pending_joints_, L, &prop_);
  }
  prop_total_ = 0.0;
  for (double s : prop_.frame_sum) prop_total_ += s;
  return prop_total_;
}

void WalkObjective::Accept() {
  if (!pending_) return;
  const int J = data_->joints;
  for (int k : *pending_frames_) {
    const size_t base = size_t(k) * J;
    for (int j : *pending_joints_) {
      const size_t i = base + j;
      cur_.t[i] = prop_.t[i];
      cur_.q[i] = prop_.q[i];
      cur_.wp[i] = prop_.wp[i];
      cur_.wq[i] = prop_.wq[i];
      cur_.term[i] = prop_.term[i];
    }
    cur_.frame_sum[k] = prop_.frame_sum[k];
  }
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
      Eigen::Vector3d e = cur_.wp[size_t(k) * J + j] - d.target.positions[size_t(k) * J + j];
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
  std::vector<Eigen::Vector3d> out(cur_.wp);
  for (int k = 0; k < d.frames; ++k)
    for (int j = 0; j < d.joints; ++j) out[size_t(k) * d.joints + j].y() -= 2.0 * L * double(k) / double(d.frames);
  return out;
}

double WalkObjective::FkDistance(const Eigen::Vector3d* local_translations, const Eigen::Quaterniond* local_rotations,
                                 double step_length_m) const {
  const Data& d = *data_;
  const int J = d.joints, K = d.frames;
  const int* parents = d.skeleton.parents.data();
  std::vector<Eigen::Vector3d> wp(J);
  std::vector<Eigen::Quaterniond> wq(J);
  double total = 0.0;
  for (int k = 0; k < K; ++k) {
    const size_t base = size_t(k) * J;
    const double progression = 2.0 * step_length_m * double(k) / double(K);
    double s = 0.0;
    for (int j = 0; j < J; ++j) {
      const int p = parents[j];
      const Eigen::Quaterniond local =
          d.rest_identity ? local_rotations[base + j] : d.skeleton.rest_rotations[j] * local_rotations[base + j];
      if (p < 0) {
        wq[j] = local;
        wp[j] = local_translations[base + j];
      } else {
        wq[j] = wq[p] * local;
        wp[j] = wp[p] + wq[p] * local_translations[base + j];
      }
      Eigen::Vector3d e = wp[j] - d.target.positions[base + j];
      e.y() -= progression;
      s += d.weights[j] * e.norm();
    }
    total += s;
  }
  return total;
}

}  // namespace walktune
