#pragma once

// A humanoid clip written in any unit, up axis and rest pose, for the detections that must not depend
// on them: the same figure and motion stored standing (identity rest) or folded (every bone along its
// parent's +X, the standing pose appearing only once the rotations are applied).

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "synthetic_clips.h"
#include "walktune/bvh/raw_clip.h"
#include "walktune/math/euler.h"

namespace walktune::testing {

// A figure in metres, Y up, facing +Z, with per-frame local rotations and a root translation.
struct HumanoidPose {
  std::vector<std::string> names;
  std::vector<int> parents;
  std::vector<Eigen::Vector3d> offsets, end_sites;
  std::vector<bool> has_end_site;
  std::vector<std::vector<Eigen::Quaterniond>> rotations;  // [frame][joint]
  std::vector<Eigen::Vector3d> root;                       // [frame]
};

// 1.75 m tall, legs 0.84 m (thigh + shin), walking forward 1 m/s with the hips and knees swinging
// by `swing_deg`, or crouched with hips flexed by `crouch_deg` and knees bent back under them.
// `named` gives CMU/Mixamo-style joint names (so roles map); otherwise j0, j1, ...
inline HumanoidPose Humanoid(int frames, double swing_deg, double crouch_deg = 0.0, bool named = true) {
  HumanoidPose h;
  auto add = [&](const std::string& name, int parent, Eigen::Vector3d offset, bool end = false,
                 Eigen::Vector3d end_site = Eigen::Vector3d::Zero()) {
    h.names.push_back(named ? name : "j" + std::to_string(h.names.size()));
    h.parents.push_back(parent);
    h.offsets.push_back(offset);
    h.has_end_site.push_back(end);
    h.end_sites.push_back(end_site);
    return int(h.names.size()) - 1;
  };
  const int hips = add("Hips", -1, {0, 0.95, 0});
  int legs[2][2];  // [side][hip, knee]
  for (int s = 0; s < 2; ++s) {
    const double x = s == 0 ? 0.1 : -0.1;
    const std::string side = s == 0 ? "Left" : "Right";
    legs[s][0] = add(side + "UpLeg", hips, {x, -0.05, 0});
    legs[s][1] = add(side + "Leg", legs[s][0], {0, -0.42, 0});
    const int foot = add(side + "Foot", legs[s][1], {0, -0.42, 0});
    add(side + "ToeBase", foot, {0, -0.06, 0.12}, true, {0, 0, 0.05});
  }
  const int spine = add("Spine", hips, {0, 0.1, 0});
  const int chest = add("Spine1", spine, {0, 0.2, 0});
  const int neck = add("Neck", chest, {0, 0.2, 0});
  add("Head", neck, {0, 0.1, 0}, true, {0, 0.15, 0});
  for (int s = 0; s < 2; ++s) {
    const double x = s == 0 ? 1.0 : -1.0;
    const std::string side = s == 0 ? "Left" : "Right";
    const int shoulder = add(side + "Shoulder", chest, {0.05 * x, 0.15, 0});
    const int arm = add(side + "Arm", shoulder, {0.12 * x, 0, 0});
    const int fore = add(side + "ForeArm", arm, {0.28 * x, 0, 0});
    add(side + "Hand", fore, {0.25 * x, 0, 0}, true, {0.08 * x, 0, 0});
  }
  const double deg = 3.14159265358979323846 / 180.0;
  const Eigen::Vector3d x_axis = Eigen::Vector3d::UnitX();
  for (int f = 0; f < frames; ++f) {
    std::vector<Eigen::Quaterniond> q(h.names.size(), Eigen::Quaterniond::Identity());
    const double phase = 2.0 * 3.14159265358979323846 * f / 30.0;
    for (int s = 0; s < 2; ++s) {
      const double swing = swing_deg * std::sin(phase + s * 3.14159265358979323846);
      q[size_t(legs[s][0])] = Eigen::AngleAxisd(-(crouch_deg + swing) * deg, x_axis);
      q[size_t(legs[s][1])] = Eigen::AngleAxisd((crouch_deg + 0.5 * std::abs(swing)) * deg, x_axis);
    }
    h.rotations.push_back(q);
    h.root.push_back(h.offsets[0] + Eigen::Vector3d(0, 0, f / 30.0));
  }
  return h;
}

// The pose as a BVH clip: lengths divided by metres_per_unit, the figure turned by `axes` (e.g. Y up
// to Z up), the root with 6 channels and every other joint with 3 (Z X Y), and, when `folded`, each
// joint's rest frame R_j turned so that its first bone lies along +X: the same world motion stored
// as q''_j = R_p^-1 q_j R_j, t''_j = R_p^-1 t_j, end sites R_j^-1 e_j. `studio` writes another studio's
// layout: a static placeholder root "joint_Root" at the origin above the hips, and 6 channels
// (X Y Z position, Z X Y rotation) on every joint, the position channels restating the OFFSET.
inline bvh::RawClip HumanoidLayout(const HumanoidPose& h, double metres_per_unit, const Eigen::Matrix3d& axes,
                                   bool folded, bool studio = false) {
  const size_t n = h.names.size();
  const Eigen::Quaterniond turn(axes);
  std::vector<Eigen::Quaterniond> rest(n, Eigen::Quaterniond::Identity());
  if (folded)
    for (size_t j = 0; j < n; ++j) {
      Eigen::Vector3d bone = Eigen::Vector3d::Zero();
      for (size_t c = j + 1; c < n && bone.isZero(); ++c)
        if (h.parents[c] == int(j)) bone = axes * h.offsets[c];
      if (bone.isZero() && h.has_end_site[j]) bone = axes * h.end_sites[j];
      if (!bone.isZero()) rest[j] = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), bone);
    }
  auto parent_rest = [&](size_t j) {
    return h.parents[j] < 0 ? Eigen::Quaterniond::Identity() : rest[size_t(h.parents[j])];
  };
  bvh::RawClip clip;
  clip.source = "humanoid";
  const std::vector<bvh::Channel> zxy = {bvh::Channel::kZrotation, bvh::Channel::kXrotation,
                                         bvh::Channel::kYrotation};
  const std::vector<bvh::Channel> six = {bvh::Channel::kXposition, bvh::Channel::kYposition,
                                         bvh::Channel::kZposition, bvh::Channel::kZrotation,
                                         bvh::Channel::kXrotation, bvh::Channel::kYrotation};
  const int shift = studio ? 1 : 0;
  if (studio) AddJoint(&clip, "joint_Root", -1, Eigen::Vector3d::Zero(), six);
  std::vector<Eigen::Vector3d> offsets(n);
  for (size_t j = 0; j < n; ++j) {
    offsets[j] = parent_rest(j).inverse() * (axes * h.offsets[j]) / metres_per_unit;
    AddJoint(&clip, h.names[j], h.parents[j] + shift, offsets[j],
             studio || j == 0 ? six : zxy);
    clip.joints.back().has_end_site = h.has_end_site[j];
    clip.joints.back().end_site = rest[j].inverse() * (axes * h.end_sites[j]) / metres_per_unit;
  }
  clip.frame_count = int(h.rotations.size());
  clip.frame_time = 1.0 / 30.0;
  for (int f = 0; f < clip.frame_count; ++f) {
    if (studio) clip.values.insert(clip.values.end(), 6, 0.0);
    for (size_t j = 0; j < n; ++j) {
      if (j == 0 || studio) {
        const Eigen::Vector3d t = j == 0 ? Eigen::Vector3d(axes * h.root[size_t(f)] / metres_per_unit) : offsets[j];
        clip.values.insert(clip.values.end(), {t.x(), t.y(), t.z()});
      }
      const Eigen::Quaterniond q = turn * h.rotations[size_t(f)][j] * turn.inverse();
      const Eigen::Vector3d e =
          QuaternionToEuler(RotationOrder::kZXY, parent_rest(j).inverse() * q * rest[j]);
      clip.values.insert(clip.values.end(), {e.x(), e.y(), e.z()});
    }
  }
  return clip;
}

// File axes of a Z-up layout: the Y-up figure turned so that Y goes to Z (and Z to -Y).
inline Eigen::Matrix3d YToZ() { return Eigen::AngleAxisd(0.5 * 3.14159265358979323846, Eigen::Vector3d::UnitX()).toRotationMatrix(); }

}  // namespace walktune::testing
