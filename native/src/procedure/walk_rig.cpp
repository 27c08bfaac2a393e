#include <cmath>
#include <string>

#include "walk_actions.h"
#include "walktune/error.h"
#include "walktune/procedure/walk_procedure.h"

namespace walktune {
namespace {

using procedure_internal::Action;

constexpr double kMinBoneM = 1e-4;

int GroupIndex(uint32_t bit) {
  int i = 0;
  while (bit > 1u) {
    bit >>= 1;
    ++i;
  }
  return i;
}

// First child of `joint` whose offset is not degenerate, -1 when none.
int AimChild(const Skeleton& s, int joint) {
  for (int c = joint + 1; c < s.joint_count(); ++c)
    if (s.parents[size_t(c)] == joint && s.rest_translations[size_t(c)].norm() > kMinBoneM) return c;
  return -1;
}

std::string JointLabel(const Skeleton& s, int j) { return "'" + s.names[size_t(j)] + "'"; }

}  // namespace

WalkRig BuildWalkRig(const Skeleton& skeleton, const RoleMap& roles) {
  const int n = skeleton.joint_count();
  if (n <= 0) throw Error("walk procedure: the skeleton has no joints");
  if (n > kMaxWalkJoints)
    throw Error("walk procedure: the skeleton has " + std::to_string(n) + " joints; at most " +
                std::to_string(kMaxWalkJoints) + " are supported");
  if (skeleton.parents.size() != size_t(n) || skeleton.rest_translations.size() != size_t(n) ||
      skeleton.rest_rotations.size() != size_t(n))
    throw Error("walk procedure: skeleton arrays disagree in length (" + std::to_string(n) + " names, " +
                std::to_string(skeleton.parents.size()) + " parents, " +
                std::to_string(skeleton.rest_translations.size()) + " rest translations, " +
                std::to_string(skeleton.rest_rotations.size()) + " rest rotations)");
  for (int j = 0; j < n; ++j)
    if (skeleton.parents[size_t(j)] >= j || skeleton.parents[size_t(j)] < -1)
      throw Error("walk procedure: joint " + JointLabel(skeleton, j) + " has a parent that does not come before it");
  std::vector<std::string> missing;
  if (!roles.IsComplete(&missing)) {
    std::string list;
    for (const std::string& m : missing) list += (list.empty() ? "" : ", ") + m;
    throw Error("walk procedure: the role map" + (roles.preset.empty() ? std::string() : " ('" + roles.preset + "')") +
                " is incomplete; missing: " + list);
  }
  auto check_index = [&](int j, const char* what) {
    if (j < -1 || j >= n) throw Error(std::string("walk procedure: role ") + what + " is out of range");
  };
  check_index(roles.pelvis, "pelvis");
  check_index(roles.head, "head");
  for (int j : roles.spine) check_index(j, "spine");
  for (int j : roles.neck) check_index(j, "neck");
  for (const LimbRoles& l : roles.side)
    for (int j : {l.hip, l.knee, l.ankle, l.toe, l.clavicle, l.shoulder, l.elbow, l.wrist}) check_index(j, "limb");

  WalkRig rig;
  rig.skeleton = &skeleton;
  rig.roles = roles;
  rig.joint_count = n;

  // Rest pose in world space.
  rig.rest_world_positions.assign(size_t(n), Eigen::Vector3d::Zero());
  rig.rest_world_rotations.assign(size_t(n), Eigen::Quaterniond::Identity());
  for (int j = 0; j < n; ++j) {
    const int p = skeleton.parents[size_t(j)];
    const Eigen::Quaterniond local = skeleton.rest_rotations[size_t(j)].normalized();
    if (p < 0) {
      rig.rest_world_positions[size_t(j)] = skeleton.rest_translations[size_t(j)];
      rig.rest_world_rotations[size_t(j)] = local;
    } else {
      rig.rest_world_positions[size_t(j)] =
          rig.rest_world_positions[size_t(p)] + rig.rest_world_rotations[size_t(p)] * skeleton.rest_translations[size_t(j)];
      rig.rest_world_rotations[size_t(j)] = rig.rest_world_rotations[size_t(p)] * local;
    }
  }
  const auto& P = rig.rest_world_positions;
  const auto& R = rig.rest_world_rotations;

  // Facing: the character's left is from the right hip to the left hip; forward = left x up. The yaw
  // that turns it to +Y is found from angles, because FromTwoVectors of opposite vectors is arbitrary.
  const LimbRoles& L = roles.limb(Side::kLeft);
  const LimbRoles& Rr = roles.limb(Side::kRight);
  Eigen::Vector3d left = P[size_t(L.hip)] - P[size_t(Rr.hip)];
  left.z() = 0.0;
  if (left.norm() < kMinBoneM) {
    left = P[size_t(L.shoulder)] - P[size_t(Rr.shoulder)];
    left.z() = 0.0;
  }
  if (left.norm() < kMinBoneM)
    throw Error("walk procedure: cannot tell which way the skeleton faces (the left and right hips and "
                "shoulders coincide in the rest pose)");
  const Eigen::Vector3d forward = left.normalized().cross(Eigen::Vector3d::UnitZ());
  const double yaw = std::atan2(forward.y(), forward.x());
  rig.facing = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2 - yaw, Eigen::Vector3d::UnitZ()));

  rig.faced_rest_positions.resize(size_t(n));
  rig.faced_rest_rotations.resize(size_t(n));
  for (int j = 0; j < n; ++j) {
    rig.faced_rest_positions[size_t(j)] = rig.facing * P[size_t(j)];
    rig.faced_rest_rotations[size_t(j)] = (rig.facing * R[size_t(j)]).normalized();
  }

  // Legs, ground and heights (the sole as the gait analysis defines it: lowest of ankle, toe, toe tip).
  double sole_sum = 0.0, leg_sum = 0.0;
  for (int s = 0; s < 2; ++s) {
    const LimbRoles& l = roles.side[s];
    rig.thigh_m[s] = (P[size_t(l.knee)] - P[size_t(l.hip)]).norm();
    rig.shin_m[s] = (P[size_t(l.ankle)] - P[size_t(l.knee)]).norm();
    if (rig.thigh_m[s] < kMinBoneM || rig.shin_m[s] < kMinBoneM)
      throw Error(std::string("walk procedure: the ") + SideName(Side(s)) + " leg has a zero-length bone (hip " +
                  JointLabel(skeleton, l.hip) + ", knee " + JointLabel(skeleton, l.knee) + ", ankle " +
                  JointLabel(skeleton, l.ankle) + ")");
    leg_sum += rig.thigh_m[s] + rig.shin_m[s];
    double sole = P[size_t(l.ankle)].z();
    if (l.toe >= 0) {
      sole = std::min(sole, P[size_t(l.toe)].z());
      if (size_t(l.toe) < skeleton.has_end_site.size() && skeleton.has_end_site[size_t(l.toe)] &&
          size_t(l.toe) < skeleton.end_sites.size())
        sole = std::min(sole, (P[size_t(l.toe)] + R[size_t(l.toe)] * skeleton.end_sites[size_t(l.toe)]).z());
    }
    rig.ankle_height_m[s] = P[size_t(l.ankle)].z() - sole;
    sole_sum += sole;
    const Eigen::Vector3d hip = rig.faced_rest_positions[size_t(l.hip)] - rig.faced_rest_positions[size_t(roles.pelvis)];
    rig.hip_lateral_m[s] = -hip.x();  // Left is -X once faced.
  }
  rig.leg_length_m = 0.5 * leg_sum;
  rig.rest_pelvis_height_m = P[size_t(roles.pelvis)].z() - 0.5 * sole_sum;
  // Callers give the standing skeleton (walktune/skeleton/standing_pose.h), whose legs hang straight
  // down from the hips; a pelvis that still sits low means the roles name the wrong joints.
  if (rig.rest_pelvis_height_m < 0.5 * rig.leg_length_m)
    throw Error("walk procedure: the pelvis " + JointLabel(skeleton, roles.pelvis) + " stands only " +
                std::to_string(rig.rest_pelvis_height_m) + " m above the feet for a leg of " +
                std::to_string(rig.leg_length_m) +
                " m; the skeleton must stand upright (Z up) with the legs below the pelvis: check which "
                "joints the role map takes for the pelvis, hips, knees and ankles");

  // Per-joint actions.
  rig.action.assign(size_t(n), uint8_t(Action::kNone));
  rig.side.assign(size_t(n), 0);
  rig.chain_index.assign(size_t(n), 0);
  rig.group.assign(size_t(n), 0u);
  rig.aim_local.assign(size_t(n), Eigen::Vector3d::Zero());
  rig.has_aim.assign(size_t(n), 0);
  auto assign = [&](int j, Action a, uint32_t group, int side, int index) {
    if (j < 0) return;
    if (rig.action[size_t(j)] != uint8_t(Action::kNone))
      throw Error("walk procedure: joint " + JointLabel(skeleton, j) + " has two roles in the role map");
    rig.action[size_t(j)] = uint8_t(a);
    rig.group[size_t(j)] = group;
    rig.side[size_t(j)] = uint8_t(side);
    rig.chain_index[size_t(j)] = index;
    rig.group_joints[GroupIndex(group)].push_back(j);
    rig.driven_joints.push_back(j);
  };
  auto aim_at = [&](int j, int target) {
    if (j < 0 || target < 0) return;
    const Eigen::Vector3d d = P[size_t(target)] - P[size_t(j)];
    if (d.norm() < kMinBoneM) return;
    rig.aim_local[size_t(j)] = R[size_t(j)].conjugate() * d.normalized();
    rig.has_aim[size_t(j)] = 1;
  };
  assign(roles.pelvis, Action::kPelvis, kGroupRoot, 0, 0);
  for (size_t k = 0; k < roles.spine.size(); ++k) assign(roles.spine[k], Action::kSpine, kGroupTrunk, 0, int(k));
  for (size_t k = 0; k < roles.neck.size(); ++k) assign(roles.neck[k], Action::kNeck, kGroupTrunk, 0, int(k));
  assign(roles.head, Action::kHead, kGroupTrunk, 0, 0);
  for (int s = 0; s < 2; ++s) {
    const LimbRoles& l = roles.side[s];
    const uint32_t leg = s == 0 ? kGroupLeftLeg : kGroupRightLeg;
    const uint32_t arm = s == 0 ? kGroupLeftArm : kGroupRightArm;
    assign(l.hip, Action::kHip, leg, s, 0);
    assign(l.knee, Action::kKnee, leg, s, 0);
    assign(l.ankle, Action::kAnkle, leg, s, 0);
    assign(l.toe, Action::kToe, leg, s, 0);
    assign(l.clavicle, Action::kClavicle, arm, s, 0);
    assign(l.shoulder, Action::kShoulder, arm, s, 0);
    assign(l.elbow, Action::kElbow, arm, s, 0);
    assign(l.wrist, Action::kWrist, arm, s, 0);
    aim_at(l.hip, l.knee);
    aim_at(l.knee, l.ankle);
    aim_at(l.shoulder, l.elbow);
    aim_at(l.elbow, l.wrist);
    const int hand = AimChild(skeleton, l.wrist);
    if (hand >= 0) {
      aim_at(l.wrist, hand);
    } else if (size_t(l.wrist) < skeleton.has_end_site.size() && skeleton.has_end_site[size_t(l.wrist)] &&
               skeleton.end_sites[size_t(l.wrist)].norm() > kMinBoneM) {
      rig.aim_local[size_t(l.wrist)] = skeleton.end_sites[size_t(l.wrist)].normalized();
      rig.has_aim[size_t(l.wrist)] = 1;
    }
    if (!rig.has_aim[size_t(l.hip)] || !rig.has_aim[size_t(l.knee)] || !rig.has_aim[size_t(l.shoulder)] ||
        !rig.has_aim[size_t(l.elbow)])
      throw Error(std::string("walk procedure: the ") + SideName(Side(s)) +
                  " limbs have coincident joints in the rest pose (hip-knee, knee-ankle, shoulder-elbow or "
                  "elbow-wrist)");
    const int first_arm = l.clavicle >= 0 ? l.clavicle : l.shoulder;
    rig.arm_reference[s] = skeleton.parents[size_t(first_arm)];
    if (rig.arm_reference[s] < 0)
      throw Error(std::string("walk procedure: the ") + SideName(Side(s)) + " arm joint " +
                  JointLabel(skeleton, first_arm) + " has no parent");
  }

  // What the pose job visits per group mask: the groups' joints and what they read, closed over
  // ancestors (parents come before their children, so one pass from the last joint back closes it).
  for (uint32_t mask = 0; mask <= kAllGroups; ++mask) {
    std::vector<char> visit(size_t(n), mask == kAllGroups ? 1 : 0);
    for (int j = 0; j < n; ++j)
      if (rig.group[size_t(j)] & mask) visit[size_t(j)] = 1;
    if (mask & (kGroupTrunk | kGroupLeftArm | kGroupRightArm)) visit[size_t(roles.pelvis)] = 1;
    for (int s = 0; s < 2; ++s)
      if (mask & (s == 0 ? kGroupLeftArm : kGroupRightArm)) visit[size_t(rig.arm_reference[s])] = 1;
    for (int j = n - 1; j >= 0; --j)
      if (visit[size_t(j)] && skeleton.parents[size_t(j)] >= 0) visit[size_t(skeleton.parents[size_t(j)])] = 1;
    for (int j = 0; j < n; ++j)
      if (visit[size_t(j)]) rig.visit_joints[mask].push_back(j);
  }
  return rig;
}

std::vector<int> ChannelJoints(const WalkRig& rig, int channel) {
  std::vector<int> out;
  const uint32_t groups = ChannelGroups(channel);
  for (int b = 0; b < 6; ++b)
    if (groups & (1u << b)) out.insert(out.end(), rig.group_joints[b].begin(), rig.group_joints[b].end());
  return out;
}

}  // namespace walktune
