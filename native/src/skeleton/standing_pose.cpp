#include "walktune/skeleton/standing_pose.h"

#include <cmath>
#include <string>

#include "walktune/anim/local_to_model_job.h"
#include "walktune/error.h"

namespace walktune {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kMinBoneM = 1e-4;
// Scores within this of the best count as equal and the earliest frame wins, so rounding in the
// world positions of a re-expressed copy cannot pick another frame of a repeating motion.
constexpr double kScoreTie = 1e-9;

void CheckSizes(const Skeleton& s, const std::vector<Quaterniond>* standing, const char* what) {
  const size_t n = s.names.size();
  if (s.parents.size() != n || s.rest_translations.size() != n || s.rest_rotations.size() != n ||
      s.has_end_site.size() != n || s.end_sites.size() != n)
    throw Error(std::string(what) + ": skeleton arrays differ in length from its " + std::to_string(n) + " names");
  for (size_t j = 0; j < n; ++j)
    if (s.parents[j] < -1 || s.parents[j] >= int(j))
      throw Error(std::string(what) + ": joint '" + s.names[j] + "' has a parent that does not come before it");
  if (standing && standing->size() != n)
    throw Error(std::string(what) + ": " + std::to_string(standing->size()) + " standing rotations for " +
                std::to_string(n) + " joints");
}

void CheckMotion(const Skeleton& s, const Motion& m, const char* what) {
  const size_t expected = size_t(std::max(m.frame_count, 0)) * s.names.size();
  if (m.frame_count < 0 || m.joint_count != int(s.names.size()) || m.translations.size() != expected ||
      m.rotations.size() != expected)
    throw Error(std::string(what) + ": the motion (" + std::to_string(m.frame_count) + " frames x " +
                std::to_string(m.joint_count) + " joints) does not match the skeleton of " +
                std::to_string(s.names.size()) + " joints");
}

// World positions and rotations of every frame; the rest pose when the motion has none.
struct Frames {
  int count = 0;
  int joints = 0;
  std::vector<Vector3d> P;
  std::vector<Quaterniond> W;
  const Vector3d& p(int t, int j) const { return P[size_t(t) * joints + j]; }
  const Quaterniond& w(int t, int j) const { return W[size_t(t) * joints + j]; }
};

Frames WorldFrames(const Skeleton& s, const Motion& m) {
  Frames f;
  f.joints = s.joint_count();
  const bool rest = m.frame_count == 0;
  f.count = rest ? 1 : m.frame_count;
  f.P.resize(size_t(f.count) * f.joints);
  f.W.resize(size_t(f.count) * f.joints);
  const std::vector<Quaterniond> identity(size_t(f.joints), Quaterniond::Identity());
  LocalToModelJob job;
  job.skeleton = &s;
  for (int t = 0; t < f.count; ++t) {
    job.translations = rest ? s.rest_translations.data() : &m.translations[size_t(t) * f.joints];
    job.rotations = rest ? identity.data() : &m.rotations[size_t(t) * f.joints];
    job.out_positions = &f.P[size_t(t) * f.joints];
    job.out_rotations = &f.W[size_t(t) * f.joints];
    if (!job.Run()) throw Error("standing pose: forward kinematics rejected the skeleton");
  }
  return f;
}

// First child of `joint` away from it, else its end site: the bone's far end at frame t, or false.
bool BoneEnd(const Skeleton& s, const Frames& f, int joint, int t, Vector3d* end) {
  for (int c = joint + 1; c < s.joint_count(); ++c)
    if (s.parents[size_t(c)] == joint && (f.p(t, c) - f.p(t, joint)).norm() > kMinBoneM) {
      *end = f.p(t, c);
      return true;
    }
  if (s.has_end_site[size_t(joint)]) {
    const Vector3d e = f.p(t, joint) + f.w(t, joint) * s.end_sites[size_t(joint)];
    if ((e - f.p(t, joint)).norm() > kMinBoneM) {
      *end = e;
      return true;
    }
  }
  return false;
}

// Heading yaw of frame t: turns the left (right hip to left hip, else shoulders) to -X. Identity when
// neither pair is mapped or both coincide.
Quaterniond Heading(const RoleMap& roles, const Frames& f, int t) {
  const LimbRoles& L = roles.limb(Side::kLeft);
  const LimbRoles& R = roles.limb(Side::kRight);
  for (const auto& pair : {std::make_pair(L.hip, R.hip), std::make_pair(L.shoulder, R.shoulder)}) {
    if (pair.first < 0 || pair.second < 0) continue;
    Vector3d left = f.p(t, pair.first) - f.p(t, pair.second);
    left.z() = 0.0;
    if (left.norm() < kMinBoneM) continue;
    const Vector3d forward = left.normalized().cross(Vector3d::UnitZ());
    return Quaterniond(Eigen::AngleAxisd(M_PI / 2 - std::atan2(forward.y(), forward.x()), Vector3d::UnitZ()));
  }
  return Quaterniond::Identity();
}

// Index of the highest score, the earliest among near-ties.
template <typename Score>
int BestFrame(int count, Score score) {
  double best = -1e300;
  for (int t = 0; t < count; ++t) best = std::max(best, score(t));
  for (int t = 0; t < count; ++t)
    if (score(t) >= best - kScoreTie) return t;
  return 0;
}

struct Reference {
  bool set = false;
  int frame = 0;
  Quaterniond G = Quaterniond::Identity();
};

class StandingRule {
 public:
  StandingRule(const Skeleton& s, const RoleMap& roles, const Frames& f) : s_(s), roles_(roles), f_(f) {}

  std::vector<Quaterniond> Run() {
    const int n = s_.joint_count();
    ref_.assign(size_t(n), Reference());
    pelvis_frame_ = PelvisFrame();
    SetMeanPosture(roles_.pelvis);
    for (int j : roles_.spine) SetMeanPosture(j);
    for (int j : roles_.neck) SetMeanPosture(j);
    SetMeanPosture(roles_.head);
    for (const LimbRoles& l : roles_.side) {
      SetLeg(l);
      SetMeanPosture(l.clavicle);
      SetSwing(l.shoulder, l.elbow, -Vector3d::UnitZ());
      SetSwing(l.elbow, l.wrist, -Vector3d::UnitZ());
      SetSwing(l.wrist, -1, -Vector3d::UnitZ());
    }
    std::vector<Quaterniond> S(static_cast<size_t>(n));
    for (int j = 0; j < n; ++j) {
      const int p = s_.parents[size_t(j)];
      if (!ref_[size_t(j)].set) {
        // Carried with the nearest placed ancestor; above the pelvis, kept as it is at its frame.
        ref_[size_t(j)] = p >= 0 ? ref_[size_t(p)] : Reference{true, pelvis_frame_, Quaterniond::Identity()};
      }
      const Reference& r = ref_[size_t(j)];
      S[size_t(j)] = (r.G * f_.w(r.frame, j)).normalized();
    }
    return S;
  }

 private:
  bool Valid(int j) const { return j >= 0 && j < s_.joint_count(); }

  bool BoneDirection(int j, int target, int t, Vector3d* d) const {
    Vector3d end;
    if (Valid(target)) {
      end = f_.p(t, target);
      if ((end - f_.p(t, j)).norm() <= kMinBoneM) return false;
    } else if (!BoneEnd(s_, f_, j, t, &end)) {
      return false;
    }
    *d = (end - f_.p(t, j)).normalized();
    return true;
  }

  // The joint's mean heading-free world rotation over the frames: mean_t(Y_t W_j(t)), as G and the
  // pelvis's frame so that what hangs below is carried rigidly. The mean is taken on quaternions
  // turned into one hemisphere; it is right-equivariant (q_t R averages to mean R), so the rule
  // stays independent of the joint frames' axes.
  void SetMeanPosture(int j) {
    if (!Valid(j)) return;
    const Quaterniond first = Heading(roles_, f_, 0) * f_.w(0, j);
    Eigen::Vector4d sum = Eigen::Vector4d::Zero();
    for (int t = 0; t < f_.count; ++t) {
      const Quaterniond q = Heading(roles_, f_, t) * f_.w(t, j);
      sum += q.coeffs().dot(first.coeffs()) < 0.0 ? Eigen::Vector4d(-q.coeffs()) : Eigen::Vector4d(q.coeffs());
    }
    Quaterniond mean;
    mean.coeffs() = sum.normalized();
    ref_[size_t(j)] = {true, pelvis_frame_, (mean * f_.w(pelvis_frame_, j).conjugate()).normalized()};
  }

  // Y_t then the minimal swing of the bone onto `axis`, at the frame where the bone is nearest it.
  void SetSwing(int j, int target, const Vector3d& axis) {
    if (!Valid(j)) return;
    Vector3d d;
    if (!BoneDirection(j, target, 0, &d)) return;  // Degenerate bone: carried with its parent.
    const int t = BestFrame(f_.count, [&](int k) {
      Vector3d dk;
      return BoneDirection(j, target, k, &dk) ? dk.dot(axis) : -2.0;
    });
    SetSwingAt(j, target, axis, t);
  }

  void SetSwingAt(int j, int target, const Vector3d& axis, int t) {
    Vector3d d;
    if (!Valid(j) || !BoneDirection(j, target, t, &d)) return;
    const Quaterniond yaw = Heading(roles_, f_, t);
    ref_[size_t(j)] = {true, t, (Quaterniond::FromTwoVectors(yaw * d, axis) * yaw).normalized()};
  }

  // The leg's mid-stance: the frame where the hip-to-ankle line is longest and most vertical.
  void SetLeg(const LimbRoles& l) {
    if (!Valid(l.hip) || !Valid(l.knee) || !Valid(l.ankle)) return;
    const double leg = (f_.p(0, l.knee) - f_.p(0, l.hip)).norm() + (f_.p(0, l.ankle) - f_.p(0, l.knee)).norm();
    if (leg <= kMinBoneM) return;
    const int t = BestFrame(f_.count, [&](int k) {
      const Vector3d down = f_.p(k, l.ankle) - f_.p(k, l.hip);
      const double length = down.norm();
      return length > kMinBoneM ? (length / leg) * (-down.z() / length) : -2.0;
    });
    SetSwingAt(l.hip, l.knee, -Vector3d::UnitZ(), t);
    SetSwingAt(l.knee, l.ankle, -Vector3d::UnitZ(), t);
    const Quaterniond yaw = Heading(roles_, f_, t);
    ref_[size_t(l.ankle)] = {true, t, yaw};
    if (Valid(l.toe)) ref_[size_t(l.toe)] = {true, t, yaw};
  }

  // Left (right hip to left hip) and up (mid-hips to the first trunk joint clear of them) at frame t.
  bool PelvisAxes(int t, Vector3d* left, Vector3d* up) const {
    const LimbRoles& L = roles_.limb(Side::kLeft);
    const LimbRoles& R = roles_.limb(Side::kRight);
    if (!Valid(L.hip) || !Valid(R.hip)) return false;
    const Vector3d a = f_.p(t, L.hip) - f_.p(t, R.hip);
    if (a.norm() <= kMinBoneM) return false;
    const Vector3d mid = 0.5 * (f_.p(t, L.hip) + f_.p(t, R.hip));
    std::vector<int> chain = roles_.spine;
    chain.insert(chain.end(), roles_.neck.begin(), roles_.neck.end());
    chain.push_back(roles_.head);
    for (int j : chain) {
      if (!Valid(j)) continue;
      Vector3d u = f_.p(t, j) - mid;
      *left = a.normalized();
      u -= u.dot(*left) * *left;
      if (u.norm() <= 0.25 * a.norm()) continue;  // Still level with the hips: look further up.
      *up = u.normalized();
      return true;
    }
    return false;
  }

  // The frame the trunk's joints are carried from: where the pelvis stands most upright.
  int PelvisFrame() const {
    return BestFrame(f_.count, [&](int t) {
      Vector3d left, up;
      return PelvisAxes(t, &left, &up) ? up.z() : -2.0;
    });
  }

  const Skeleton& s_;
  const RoleMap& roles_;
  const Frames& f_;
  std::vector<Reference> ref_;
  int pelvis_frame_ = 0;
};

}  // namespace

std::vector<Quaterniond> ComputeStandingRotations(const Skeleton& skeleton, const Motion& motion,
                                                  const RoleMap& roles) {
  CheckSizes(skeleton, nullptr, "standing pose");
  CheckMotion(skeleton, motion, "standing pose");
  if (skeleton.joint_count() == 0) return {};
  const Frames frames = WorldFrames(skeleton, motion);
  return StandingRule(skeleton, roles, frames).Run();
}

Skeleton StandingSkeleton(const Skeleton& skeleton, const std::vector<Quaterniond>& standing) {
  CheckSizes(skeleton, &standing, "standing skeleton");
  Skeleton out = skeleton;
  const int n = skeleton.joint_count();
  for (int j = 0; j < n; ++j) {
    const int p = skeleton.parents[size_t(j)];
    if (p >= 0) out.rest_translations[size_t(j)] = standing[size_t(p)] * skeleton.rest_translations[size_t(j)];
    out.rest_rotations[size_t(j)] = Quaterniond::Identity();
    out.end_sites[size_t(j)] = standing[size_t(j)] * skeleton.end_sites[size_t(j)];
  }
  return out;
}

Motion ToStandingMotion(const Skeleton& skeleton, const Motion& motion, const std::vector<Quaterniond>& standing) {
  CheckSizes(skeleton, &standing, "standing motion");
  CheckMotion(skeleton, motion, "standing motion");
  Motion out = motion;
  const int n = skeleton.joint_count();
  for (int t = 0; t < motion.frame_count; ++t)
    for (int j = 0; j < n; ++j) {
      const size_t at = size_t(t) * n + j;
      const int p = skeleton.parents[size_t(j)];
      const Quaterniond sp = p >= 0 ? standing[size_t(p)] : Quaterniond::Identity();
      out.translations[at] = sp * motion.translations[at];
      out.rotations[at] =
          (sp * skeleton.rest_rotations[size_t(j)] * motion.rotations[at] * standing[size_t(j)].conjugate()).normalized();
    }
  return out;
}

Motion FromStandingMotion(const Skeleton& skeleton, const Motion& standing_motion,
                          const std::vector<Quaterniond>& standing) {
  CheckSizes(skeleton, &standing, "standing motion");
  CheckMotion(skeleton, standing_motion, "standing motion");
  Motion out = standing_motion;
  const int n = skeleton.joint_count();
  for (int t = 0; t < standing_motion.frame_count; ++t)
    for (int j = 0; j < n; ++j) {
      const size_t at = size_t(t) * n + j;
      const int p = skeleton.parents[size_t(j)];
      const Quaterniond sp_inv = p >= 0 ? standing[size_t(p)].conjugate() : Quaterniond::Identity();
      out.translations[at] = sp_inv * standing_motion.translations[at];
      out.rotations[at] = (skeleton.rest_rotations[size_t(j)].conjugate() * sp_inv * standing_motion.rotations[at] *
                           standing[size_t(j)])
                              .normalized();
    }
  return out;
}

namespace {

std::vector<Quaterniond> RestWorldRotations(const Skeleton& s) {
  std::vector<Quaterniond> w(size_t(s.joint_count()));
  for (int j = 0; j < s.joint_count(); ++j) {
    const int p = s.parents[size_t(j)];
    w[size_t(j)] = ((p >= 0 ? w[size_t(p)] : Quaterniond::Identity()) * s.rest_rotations[size_t(j)]).normalized();
  }
  return w;
}

}  // namespace

std::vector<Quaterniond> StandingOffsets(const Skeleton& skeleton, const std::vector<Quaterniond>& standing) {
  CheckSizes(skeleton, &standing, "standing offsets");
  const std::vector<Quaterniond> rest = RestWorldRotations(skeleton);
  std::vector<Quaterniond> out(rest.size());
  for (size_t j = 0; j < rest.size(); ++j) out[j] = (standing[j] * rest[j].conjugate()).normalized();
  return out;
}

std::vector<Quaterniond> StandingFromOffsets(const Skeleton& skeleton, const std::vector<Quaterniond>& offsets) {
  CheckSizes(skeleton, &offsets, "standing offsets");
  const std::vector<Quaterniond> rest = RestWorldRotations(skeleton);
  std::vector<Quaterniond> out(rest.size());
  for (size_t j = 0; j < rest.size(); ++j) {
    if (!offsets[j].coeffs().allFinite() || std::abs(offsets[j].norm() - 1.0) > 1e-6)
      throw Error("standing offsets: joint '" + skeleton.names[j] + "' has no unit rotation");
    out[j] = (offsets[j] * rest[j]).normalized();
  }
  return out;
}

std::vector<Quaterniond> StandingRotationsOf(const ImportedClip& clip, const RoleMap& roles) {
  if (clip.standing.empty()) {
    try {
      return ComputeStandingRotations(clip.skeleton, clip.motion, roles);
    } catch (const Error& e) {
      throw Error(clip.source, 0, e.message());
    }
  }
  if (clip.standing.size() != size_t(clip.skeleton.joint_count()))
    throw Error(clip.source, 0, "the clip carries " + std::to_string(clip.standing.size()) +
                                    " standing rotations for " + std::to_string(clip.skeleton.joint_count()) +
                                    " joints");
  for (size_t j = 0; j < clip.standing.size(); ++j)
    if (!clip.standing[j].coeffs().allFinite() || std::abs(clip.standing[j].norm() - 1.0) > 1e-6)
      throw Error(clip.source, 0, "the standing rotation of joint '" + clip.skeleton.names[j] +
                                      "' is not a unit quaternion");
  return clip.standing;
}

}  // namespace walktune
