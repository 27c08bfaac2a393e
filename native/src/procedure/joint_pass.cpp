// The pose job's second half: one pass over the joints, parent first, turning planned frame targets
// into local poses, for a block of frames at a time. Each joint's work is the same for every frame, so
// the frames of a block go through it side by side (lanes::kLanes of them, as vector registers) and the
// per-joint decisions are taken once per block instead of once per frame.
#include <algorithm>
#include <cmath>
#include <vector>

#include "lane_math.h"
#include "walk_actions.h"
#include "walk_frame.h"

namespace walktune::procedure_internal {
namespace {

using lanes::kLanes;
using lanes::Quat;
using lanes::Vec;

// The targets of a block's frames, component by component, plus what the arms derive from them.
struct BlockTargets {
  Vec pelvis;
  Quat pelvis_delta, spine_step, spine_total, neck_step;
  Vec ankle[2], pole[2];
  Quat foot[2], toe[2];
  Quat clavicle[2];      // AxisAngle(-clavicle, Z): the clavicle's swing in the chest's frame.
  Vec arm_dir[2][3];     // AxisAngle(flex, X) * abducted_down of the shoulder, elbow and wrist.
};

void Transpose(const FrameTargets* const* f, bool trunk, const bool arms[2], BlockTargets* b) {
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Z = Eigen::Vector3d::UnitZ();
  for (int l = 0; l < kLanes; ++l) {
    const FrameTargets& t = *f[l];
    b->pelvis.Set(l, t.pelvis);
    b->pelvis_delta.Set(l, t.pelvis_delta);
    if (trunk) {  // Planned only when the trunk or an arm is evaluated.
      b->spine_step.Set(l, t.spine_step);
      b->spine_total.Set(l, t.spine_total);
      b->neck_step.Set(l, t.neck_step);
    }
    for (int s = 0; s < 2; ++s) {
      b->ankle[s].Set(l, t.ankle[s]);
      b->pole[s].Set(l, t.pole[s]);
      b->foot[s].Set(l, t.foot[s]);
      b->toe[s].Set(l, t.toe[s]);
      if (!arms[s]) continue;
      b->clavicle[s].Set(l, AxisAngle(-t.clavicle[s], Z));
      // Shoulder, elbow and wrist flex by the swing plus the joints above them.
      const double flex[3] = {t.swing[s], t.swing[s] + t.elbow[s], t.swing[s] + t.elbow[s] + t.wrist[s]};
      for (int a = 0; a < 3; ++a) b->arm_dir[s][a].Set(l, AxisAngle(flex[a], X) * t.abducted_down[s]);
    }
  }
}

// SolveKnee of walk_pose_job.cpp's first version, lane by lane: the knee of a two-bone chain hip ->
// knee -> ankle with bone lengths a, b, bending toward `pole`, the target clamped into reach.
void SolveKnees(const Vec& hip, const Vec& target, double a, double b, const Vec& pole, Vec* knee) {
  const double d_min = std::abs(a - b) + 1e-9, d_max = (a + b) * (1.0 - 1e-9);
  for (int l = 0; l < kLanes; ++l) {
    double ax = target.x[l] - hip.x[l], ay = target.y[l] - hip.y[l], az = target.z[l] - hip.z[l];
    double d = std::sqrt(lanes::Dot(ax, ay, az, ax, ay, az));
    // Both sides of every choice are computed and one is selected, so the loop has no branches.
    const bool coincident = d < 1e-12;
    const double dd = coincident ? 1.0 : d;
    const double ux = ax / dd, uy = ay / dd, uz = az / dd;
    ax = coincident ? -0.0 : ux;
    ay = coincident ? -0.0 : uy;
    az = coincident ? -1.0 : uz;
    d = coincident ? d_min : d;
    d = d < d_min ? d_min : d;  // std::max(d, d_min)
    d = d_max < d ? d_max : d;  // std::min(d, d_max)
    const double x = (a * a - b * b + d * d) / (2.0 * d);
    const double h2 = a * a - x * x;
    const double h = std::sqrt(0.0 < h2 ? h2 : 0.0);  // std::max(0.0, h2)
    const double pd = lanes::Dot(pole.x[l], pole.y[l], pole.z[l], ax, ay, az);
    double nx = pole.x[l] - pd * ax, ny = pole.y[l] - pd * ay, nz = pole.z[l] - pd * az;
    const bool along = lanes::Dot(nx, ny, nz, nx, ny, nz) < 1e-16;
    nx = along ? 0.0 - ay * ax : nx;
    ny = along ? 1.0 - ay * ay : ny;
    nz = along ? 0.0 - ay * az : nz;
    const double n2 = lanes::Dot(nx, ny, nz, nx, ny, nz);
    const double ns = std::sqrt(n2);
    const double nn = n2 > 0.0 ? ns : 1.0;
    nx /= nn, ny /= nn, nz /= nn;
    knee->x[l] = (hip.x[l] + x * ax) + h * nx;
    knee->y[l] = (hip.y[l] + x * ay) + h * ny;
    knee->z[l] = (hip.z[l] + x * az) + h * nz;
  }
}

void Difference(const Vec& a, const Vec& b, Vec* r) {
  for (int l = 0; l < kLanes; ++l) r->x[l] = a.x[l] - b.x[l], r->y[l] = a.y[l] - b.y[l], r->z[l] = a.z[l] - b.z[l];
}

// world = Aim(inherit, aim_local, to): the rest bone direction turned onto `to` by the least rotation.
void Aim(const Quat& inherit, const Eigen::Vector3d& aim_local, const Vec& to, Quat* world) {
  Vec from;
  lanes::Rotate(inherit, aim_local, &from);
  lanes::AimLanes(inherit, from, to, world);
}

}  // namespace

namespace lanes {

// Lanes of AimLanes whose directions are almost opposite, which Eigen solves with an SVD: recomputed
// with Eigen itself.
void AimOpposite(const Quat& base, const Vec& from, const Vec& to, const double* c, Quat* r) {
  for (int l = 0; l < kLanes; ++l) {
    if (!(c[l] < -1.0 + Eigen::NumTraits<double>::dummy_precision())) continue;
    if (to.Get(l).squaredNorm() < 1e-24) continue;
    r->Set(l, Eigen::Quaterniond::FromTwoVectors(from.Get(l), to.Get(l)) * base.Get(l));
  }
}

// Every value is computed in every lane and then selected, so the loop has no branches (and
// vectorises).
void AimLanes(const Quat& base, const Vec& from, const Vec& to, Quat* r) {
  alignas(64) double c_of[kLanes];
  Quat t;
  for (int l = 0; l < kLanes; ++l) {
    const double fz2 = Dot(from.x[l], from.y[l], from.z[l], from.x[l], from.y[l], from.z[l]);
    const double tz2 = Dot(to.x[l], to.y[l], to.z[l], to.x[l], to.y[l], to.z[l]);
    // normalized(): divided by the norm, left as is when zero.
    const double fs = std::sqrt(fz2), ts = std::sqrt(tz2);
    const double fn = fz2 > 0.0 ? fs : 1.0, tn = tz2 > 0.0 ? ts : 1.0;
    const double v0x = from.x[l] / fn, v0y = from.y[l] / fn, v0z = from.z[l] / fn;
    const double v1x = to.x[l] / tn, v1y = to.y[l] / tn, v1z = to.z[l] / tn;
    const double c = Dot(v1x, v1y, v1z, v0x, v0y, v0z);
    c_of[l] = c;
    const double ax = v0y * v1z - v0z * v1y, ay = v0z * v1x - v0x * v1z, az = v0x * v1y - v0y * v1x;
    const double s = std::sqrt((1.0 + c) * 2.0);
    const double invs = 1.0 / s;
    const double qw = s * 0.5, qx = ax * invs, qy = ay * invs, qz = az * invs;
    const double bw = base.w[l], bx = base.x[l], by = base.y[l], bz = base.z[l];
    double rw, rx, ry, rz;
    MulLane(qw, qx, qy, qz, bw, bx, by, bz, &rw, &rx, &ry, &rz);
    const bool tiny = tz2 < 1e-24;
    t.w[l] = tiny ? bw : rw;
    t.x[l] = tiny ? bx : rx;
    t.y[l] = tiny ? by : ry;
    t.z[l] = tiny ? bz : rz;
  }
  *r = t;
  bool opposite = false;
  for (int l = 0; l < kLanes; ++l) opposite |= c_of[l] < -1.0 + Eigen::NumTraits<double>::dummy_precision();
  if (opposite) AimOpposite(base, from, to, c_of, r);
}

}  // namespace lanes

namespace {

bool ShouldWrite(uint32_t joint_group, uint32_t groups) {
  return joint_group ? (joint_group & groups) != 0 : groups == kAllGroups;
}

// Per-thread scratch of the pass: world rotation and position per joint for one block. Grown, never
// shrunk, so a thread allocates only on its first block of a larger rig.
struct PassScratch {
  std::vector<Quat> W;
  std::vector<Vec> pos;
};

void EvaluateBlock(const WalkRig& rig, const FrameTargets* const* f, const int* frame_of_lane, int count,
                   uint32_t groups, const PoseSink& out) {
  const bool legs[2] = {(groups & kGroupLeftLeg) != 0, (groups & kGroupRightLeg) != 0};
  const bool arms[2] = {(groups & kGroupLeftArm) != 0, (groups & kGroupRightArm) != 0};
  const bool trunk = (groups & (kGroupTrunk | kGroupLeftArm | kGroupRightArm)) != 0;
  const Skeleton& sk = *rig.skeleton;
  thread_local PassScratch scratch;
  if (int(scratch.W.size()) < rig.joint_count) {
    scratch.W.resize(size_t(rig.joint_count));
    scratch.pos.resize(size_t(rig.joint_count));
  }
  Quat* W = scratch.W.data();
  Vec* pos = scratch.pos.data();
  // World deltas from the faced rest pose, read back at the pelvis and at the arms' chests only.
  const int delta_joint[3] = {rig.roles.pelvis, rig.arm_reference[0], rig.arm_reference[1]};
  Quat D[3];
  auto delta_of = [&](int j) -> const Quat& { return D[j == delta_joint[0] ? 0 : j == delta_joint[1] ? 1 : 2]; };

  bool contiguous = true;
  for (int l = 1; l < count; ++l) contiguous &= frame_of_lane[l] == frame_of_lane[0] + l;
  BlockTargets t;
  Transpose(f, trunk, arms, &t);
  Quat identity;
  identity.Fill(Eigen::Quaterniond::Identity());
  Vec origin;
  origin.Fill(Eigen::Vector3d::Zero());

  Quat inherit, world, d, local;
  Vec translation, to, knee[2];
  const std::vector<int>& visit = rig.visit_joints[groups & kAllGroups];
  const bool all = visit.empty() && groups != 0;  // A rig built by hand may lack the visit lists.
  const int visit_count = all ? rig.joint_count : int(visit.size());
  for (int v = 0; v < visit_count; ++v) {
    const int j = all ? v : visit[size_t(v)];
    const int parent = sk.parents[size_t(j)];
    const Quat& parent_rot = parent >= 0 ? W[parent] : identity;
    const Vec& parent_pos = parent >= 0 ? pos[parent] : origin;
    const Eigen::Quaterniond& faced = rig.faced_rest_rotations[size_t(j)];
    const Eigen::Vector3d& rest_translation = sk.rest_translations[size_t(j)];
    lanes::Mul(parent_rot, sk.rest_rotations[size_t(j)], &inherit);
    lanes::Rotate(parent_rot, rest_translation, &to);
    for (int l = 0; l < kLanes; ++l)
      pos[j].x[l] = parent_pos.x[l] + to.x[l], pos[j].y[l] = parent_pos.y[l] + to.y[l],
      pos[j].z[l] = parent_pos.z[l] + to.z[l];
    bool moved = false;  // The local translation is the pelvis's own, not the rest one.
    const int s = rig.side[size_t(j)];
    const Quat* result = &inherit;
    switch (Action(rig.action[size_t(j)])) {
      case Action::kNone: break;
      case Action::kPelvis:
        lanes::Mul(t.pelvis_delta, faced, &world);
        result = &world;
        pos[j] = t.pelvis;
        if (parent >= 0) {
          Difference(t.pelvis, parent_pos, &to);
          lanes::ConjugateRotate(parent_rot, to, &translation);
        } else {
          translation = t.pelvis;
        }
        moved = true;
        break;
      case Action::kSpine:
        if (!trunk) break;
        d = delta_of(rig.roles.pelvis);
        for (int k = 0; k <= rig.chain_index[size_t(j)]; ++k) lanes::Mul(d, t.spine_step, &d);
        lanes::Mul(d, faced, &world);
        result = &world;
        break;
      case Action::kNeck:
      case Action::kHead: {
        if (!trunk) break;
        // Chest = the pelvis delta times the whole spine rotation; each neck joint adds one share.
        lanes::Mul(delta_of(rig.roles.pelvis), t.spine_total, &d);
        const int shares = rig.action[size_t(j)] == uint8_t(Action::kHead) ? int(rig.roles.neck.size()) + 1
                                                                           : rig.chain_index[size_t(j)] + 1;
        for (int k = 0; k < shares; ++k) lanes::Mul(d, t.neck_step, &d);
        lanes::Mul(d, faced, &world);
        result = &world;
        break;
      }
      case Action::kHip:
        if (!legs[s]) break;
        SolveKnees(pos[j], t.ankle[s], rig.thigh_m[s], rig.shin_m[s], t.pole[s], &knee[s]);
        Difference(knee[s], pos[j], &to);
        Aim(inherit, rig.aim_local[size_t(j)], to, &world);
        result = &world;
        break;
      case Action::kKnee:
        if (!legs[s]) break;
        Difference(t.ankle[s], pos[j], &to);
        Aim(inherit, rig.aim_local[size_t(j)], to, &world);
        result = &world;
        break;
      case Action::kAnkle:
        lanes::Mul(t.foot[s], faced, &world);
        result = &world;
        break;
      case Action::kToe:
        lanes::Mul(t.toe[s], faced, &world);
        result = &world;
        break;
      case Action::kClavicle:
        if (!arms[s]) break;
        lanes::Mul(delta_of(rig.arm_reference[s]), t.clavicle[s], &d);
        lanes::Mul(d, faced, &world);
        result = &world;
        break;
      case Action::kShoulder:
      case Action::kElbow:
      case Action::kWrist: {
        if (!arms[s] || !rig.has_aim[size_t(j)]) break;
        const Action a = Action(rig.action[size_t(j)]);
        const int which = a == Action::kShoulder ? 0 : a == Action::kElbow ? 1 : 2;
        lanes::Rotate(delta_of(rig.arm_reference[s]), t.arm_dir[s][which], &to);
        Aim(inherit, rig.aim_local[size_t(j)], to, &world);
        result = &world;
        break;
      }
    }
    W[j] = *result;
    for (int k = 0; k < 3; ++k)
      if (j == delta_joint[k]) {
        Quat faced_inverse_free;
        lanes::Mul(*result, faced.conjugate(), &faced_inverse_free);
        D[k] = faced_inverse_free;
      }
    if (!ShouldWrite(rig.group[size_t(j)], groups)) continue;
    lanes::ConjugateMul(inherit, *result, &local);
    if (!moved) translation.Fill(rest_translation);
    if (out.fields && contiguous) {
      // The fields are frame-contiguous per joint: one run of `count` values per field.
      double* o = out.fields + size_t(j) * kPoseFieldCount * out.stride + size_t(frame_of_lane[0]);
      const double* from[kPoseFieldCount] = {translation.x, translation.y, translation.z, local.w,
                                             local.x,       local.y,       local.z};
      for (int field = 0; field < kPoseFieldCount; ++field)
        std::copy(from[field], from[field] + count, o + size_t(field) * out.stride);
      continue;
    }
    for (int l = 0; l < count; ++l) out.Write(frame_of_lane[l], j, translation.Get(l), local.Get(l));
  }
}

}  // namespace

void EvaluateFrames(const WalkRig& rig, const FrameTargets* targets, const int* frames, int count, uint32_t groups,
                    const PoseSink& out) {
  for (int first = 0; first < count; first += kLanes) {
    const int n = std::min(kLanes, count - first);
    const FrameTargets* lane_targets[kLanes];
    int frame_of_lane[kLanes];
    // A short last block repeats its last frame in the spare lanes, which are computed and not written.
    for (int l = 0; l < kLanes; ++l) {
      const int i = first + std::min(l, n - 1);
      lane_targets[l] = &targets[i];
      frame_of_lane[l] = frames ? frames[i] : i;
    }
    EvaluateBlock(rig, lane_targets, frame_of_lane, n, groups, out);
  }
}

}  // namespace walktune::procedure_internal
