// The joint pass over one block of frames, written once and included by each per-width translation
// unit (joint_pass_sse2.cpp, _avx2.cpp, _avx512.cpp), which compiles it with its own instruction-set
// flags. No include guard and an unnamed namespace on purpose, for the reasons lane_math.h gives.
//
// Each joint's work is the same for every frame, so the frames of a block go through it side by side
// and the per-joint decisions are taken once per block. The arithmetic is, operation for operation,
// that of the per-frame Eigen pass it replaced (see lane_math.h), so results are the same bits.
#include "lane_math.h"
#include "walk_actions.h"

namespace walktune::procedure_internal {
namespace {

using lanes::kLanes;
using lanes::Quat;
using lanes::Vec;

// The knee of a two-bone chain hip -> knee -> ankle with bone lengths a, b, bending toward `pole`,
// the target distance clamped into the reachable shell. Both sides of every choice are computed and
// one is selected, so the loop has no branches.
void SolveKnees(const Vec& hip, const Vec& target, double a, double b, const Vec& pole, Vec* knee) {
  const double d_min = __builtin_fabs(a - b) + 1e-9, d_max = (a + b) * (1.0 - 1e-9);
  for (int l = 0; l < kLanes; ++l) {
    double ax = target.x[l] - hip.x[l], ay = target.y[l] - hip.y[l], az = target.z[l] - hip.z[l];
    double d = __builtin_sqrt(lanes::Dot(ax, ay, az, ax, ay, az));
    const bool coincident = d < 1e-12;
    const double dd = coincident ? 1.0 : d;
    const double ux = ax / dd, uy = ay / dd, uz = az / dd;
    ax = coincident ? -0.0 : ux;  // -UnitZ()
    ay = coincident ? -0.0 : uy;
    az = coincident ? -1.0 : uz;
    d = coincident ? d_min : d;
    d = d < d_min ? d_min : d;  // std::max(d, d_min)
    d = d_max < d ? d_max : d;  // std::min(d, d_max)
    const double x = (a * a - b * b + d * d) / (2.0 * d);
    const double h2 = a * a - x * x;
    const double h = __builtin_sqrt(0.0 < h2 ? h2 : 0.0);  // std::max(0.0, h2)
    const double pd = lanes::Dot(pole.x[l], pole.y[l], pole.z[l], ax, ay, az);
    double nx = pole.x[l] - pd * ax, ny = pole.y[l] - pd * ay, nz = pole.z[l] - pd * az;
    const bool along = lanes::Dot(nx, ny, nz, nx, ny, nz) < 1e-16;  // Pole along the leg: bend forward.
    nx = along ? 0.0 - ay * ax : nx;
    ny = along ? 1.0 - ay * ay : ny;
    nz = along ? 0.0 - ay * az : nz;
    const double n2 = lanes::Dot(nx, ny, nz, nx, ny, nz);
    const double ns = __builtin_sqrt(n2);
    const double nn = n2 > 0.0 ? ns : 1.0;  // normalize(): unchanged when zero.
    nx /= nn, ny /= nn, nz /= nn;
    knee->x[l] = (hip.x[l] + x * ax) + h * nx;
    knee->y[l] = (hip.y[l] + x * ay) + h * ny;
    knee->z[l] = (hip.z[l] + x * az) + h * nz;
  }
}

inline void Difference(const Vec& a, const Vec& b, Vec* r) {
  for (int l = 0; l < kLanes; ++l) r->x[l] = a.x[l] - b.x[l], r->y[l] = a.y[l] - b.y[l], r->z[l] = a.z[l] - b.z[l];
}

// world = the rest bone direction (aim_local in the joint's frame) turned onto `to` by the least
// rotation, times inherit. Products of unit quaternions stay unit to rounding; renormalising every
// joint would cost a good part of the pass for nothing.
inline void Aim(const Quat& inherit, const double* aim_local, const Vec& to, Quat* world) {
  Vec from;
  lanes::Rotate(inherit, aim_local, &from);
  lanes::AimLanes(inherit, from, to, world);
}

inline bool ShouldWrite(uint32_t joint_group, uint32_t groups) {
  return joint_group ? (joint_group & groups) != 0 : groups == kAllGroups;
}

void WritePoses(const PassOutput& out, int j, const int* frame_of_lane, int count, const Vec& translation,
                const Quat& rotation) {
  bool contiguous = true;
  for (int l = 1; l < count; ++l) contiguous &= frame_of_lane[l] == frame_of_lane[0] + l;
  if (out.fields) {
    // Joint-major fields: each field of the joint a run over frames.
    const double* field_of[kPassFieldCount] = {translation.x, translation.y, translation.z, rotation.w,
                                               rotation.x,    rotation.y,    rotation.z};
    double* o = out.fields + size_t(j) * kPassFieldCount * out.stride;
    for (int field = 0; field < kPassFieldCount; ++field) {
      double* f = o + size_t(field) * out.stride;
      if (contiguous) {
        double* run = f + frame_of_lane[0];
        for (int l = 0; l < count; ++l) run[l] = field_of[field][l];
      } else {
        for (int l = 0; l < count; ++l) f[frame_of_lane[l]] = field_of[field][l];
      }
    }
    return;
  }
  for (int l = 0; l < count; ++l) {
    const size_t at = size_t(frame_of_lane[l]) * out.joint_count + size_t(j);
    double* t = out.translations + 3 * at;
    double* r = out.rotations + 4 * at;
    t[0] = translation.x[l], t[1] = translation.y[l], t[2] = translation.z[l];
    r[0] = rotation.x[l], r[1] = rotation.y[l], r[2] = rotation.z[l], r[3] = rotation.w[l];
  }
}

void EvaluateBlock(const JointPassRig& rig, const BlockTargets& t, const int* frame_of_lane, int count,
                   uint32_t groups, const PassOutput& out, Quat* W, Vec* pos) {
  const bool legs[2] = {(groups & kGroupLeftLeg) != 0, (groups & kGroupRightLeg) != 0};
  const bool arms[2] = {(groups & kGroupLeftArm) != 0, (groups & kGroupRightArm) != 0};
  const bool trunk = (groups & (kGroupTrunk | kGroupLeftArm | kGroupRightArm)) != 0;
  // World deltas from the faced rest pose, read back at the pelvis and at the arms' chests only.
  const int delta_joint[3] = {rig.pelvis, rig.arm_reference[0], rig.arm_reference[1]};
  Quat D[3];
  auto delta_of = [&](int j) -> const Quat& { return D[j == delta_joint[0] ? 0 : j == delta_joint[1] ? 1 : 2]; };

  Quat identity;
  lanes::Fill(&identity, 1.0, 0.0, 0.0, 0.0);
  Vec origin;
  const double zero[3] = {0.0, 0.0, 0.0};
  lanes::Fill(&origin, zero);
  Quat inherit, d, local;
  Vec translation, to, knee;
  for (int v = 0; v < rig.visit_count; ++v) {
    const int j = rig.visit[v];
    const int parent = rig.parents[j];
    const Quat& parent_rot = parent >= 0 ? W[parent] : identity;
    const Vec& parent_pos = parent >= 0 ? pos[parent] : origin;
    const double* faced = rig.faced_rest_rotations + 4 * size_t(j);
    const double* rest_translation = rig.rest_translations + 3 * size_t(j);
    const double* aim_local = rig.aim_local + 3 * size_t(j);
    lanes::Mul(parent_rot, rig.rest_rotations + 4 * size_t(j), &inherit);
    lanes::Rotate(parent_rot, rest_translation, &to);
    Vec& p = pos[j];
    for (int l = 0; l < kLanes; ++l)
      p.x[l] = parent_pos.x[l] + to.x[l], p.y[l] = parent_pos.y[l] + to.y[l], p.z[l] = parent_pos.z[l] + to.z[l];
    bool moved = false;  // The local translation is the pelvis's own, not the rest one.
    const int s = rig.side[j];
    Quat& w = W[j];
    bool aimed = true;  // w holds the joint's world rotation; else it is `inherit`.
    switch (Action(rig.action[j])) {
      case Action::kNone: aimed = false; break;
      case Action::kPelvis:
        lanes::Mul(t.pelvis_delta, faced, &w);
        p = t.pelvis;
        if (parent >= 0) {
          Difference(t.pelvis, parent_pos, &to);
          lanes::ConjugateRotate(parent_rot, to, &translation);
        } else {
          translation = t.pelvis;
        }
        moved = true;
        break;
      case Action::kSpine:
        if (!trunk) {
          aimed = false;
          break;
        }
        d = delta_of(rig.pelvis);
        for (int k = 0; k <= rig.chain_index[j]; ++k) lanes::Mul(d, t.spine_step, &d);
        lanes::Mul(d, faced, &w);
        break;
      case Action::kNeck:
      case Action::kHead: {
        if (!trunk) {
          aimed = false;
          break;
        }
        // Chest = the pelvis delta times the whole spine rotation; each neck joint adds one share.
        lanes::Mul(delta_of(rig.pelvis), t.spine_total, &d);
        const int shares = rig.action[j] == uint8_t(Action::kHead) ? rig.neck_count + 1 : rig.chain_index[j] + 1;
        for (int k = 0; k < shares; ++k) lanes::Mul(d, t.neck_step, &d);
        lanes::Mul(d, faced, &w);
        break;
      }
      case Action::kHip:
        if (!legs[s]) {
          aimed = false;
          break;
        }
        SolveKnees(p, t.ankle[s], rig.thigh[s], rig.shin[s], t.pole[s], &knee);
        Difference(knee, p, &to);
        Aim(inherit, aim_local, to, &w);
        break;
      case Action::kKnee:
        if (!legs[s]) {
          aimed = false;
          break;
        }
        Difference(t.ankle[s], p, &to);
        Aim(inherit, aim_local, to, &w);
        break;
      case Action::kAnkle: lanes::Mul(t.foot[s], faced, &w); break;
      case Action::kToe: lanes::Mul(t.toe[s], faced, &w); break;
      case Action::kClavicle:
        if (!arms[s]) {
          aimed = false;
          break;
        }
        lanes::Mul(delta_of(rig.arm_reference[s]), t.clavicle[s], &d);
        lanes::Mul(d, faced, &w);
        break;
      case Action::kShoulder:
      case Action::kElbow:
      case Action::kWrist: {
        if (!arms[s] || !rig.has_aim[j]) {
          aimed = false;
          break;
        }
        const Action a = Action(rig.action[j]);
        const int which = a == Action::kShoulder ? 0 : a == Action::kElbow ? 1 : 2;
        lanes::Rotate(delta_of(rig.arm_reference[s]), t.arm_dir[s][which], &to);
        Aim(inherit, aim_local, to, &w);
        break;
      }
    }
    if (!aimed) w = inherit;
    for (int k = 0; k < 3; ++k)
      if (j == delta_joint[k]) lanes::MulConjugate(w, faced, &D[k]);
    if (!ShouldWrite(rig.group[j], groups)) continue;
    lanes::ConjugateMul(inherit, w, &local);
    if (!moved) lanes::Fill(&translation, rest_translation);
    WritePoses(out, j, frame_of_lane, count, translation, local);
  }
}

}  // namespace
}  // namespace walktune::procedure_internal
