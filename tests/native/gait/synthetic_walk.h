#pragma once

// Hand-made walks with known footprints, for testing that the gait measures are exact.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "walktune/skeleton/roles.h"
#include "walktune/skeleton/skeleton.h"

namespace walktune::testing {

// Joints of the synthetic skeleton.
enum SyntheticJoint { kPelvis, kLHip, kLKnee, kLAnkle, kLToe, kRHip, kRKnee, kRAnkle, kRToe, kJointCount };

// Rest pose: pelvis 0.9 m up, legs straight down, ankle 0.05 m above the toe's end site (the sole).
constexpr double kRestAnkleHeight = 0.05;
constexpr double kRestToeDrop = 0.03;  // Toe joint below the ankle; its end site 0.02 below the toe.
constexpr double kLegLength = 0.8;

inline Skeleton SyntheticSkeleton() {
  Skeleton s;
  s.names = {"pelvis", "l_hip", "l_knee", "l_ankle", "l_toe", "r_hip", "r_knee", "r_ankle", "r_toe"};
  s.parents = {-1, 0, 1, 2, 3, 0, 5, 6, 7};
  const double side[2] = {0.1, -0.1};
  s.rest_translations = {Eigen::Vector3d(0, 0, 0.9)};
  for (int k = 0; k < 2; ++k) {
    s.rest_translations.push_back({side[k], 0, -0.05});
    s.rest_translations.push_back({0, 0, -0.4});
    s.rest_translations.push_back({0, 0, -0.4});
    s.rest_translations.push_back({0, 0.1, -kRestToeDrop});
  }
  s.rest_rotations.assign(kJointCount, Eigen::Quaterniond::Identity());
  s.rotation_orders.assign(kJointCount, RotationOrder::kZYX);
  s.has_end_site.assign(kJointCount, false);
  s.end_sites.assign(kJointCount, Eigen::Vector3d::Zero());
  s.has_end_site[kLToe] = s.has_end_site[kRToe] = true;
  s.end_sites[kLToe] = s.end_sites[kRToe] = Eigen::Vector3d(0, 0.05, -0.02);
  return s;
}

inline RoleMap SyntheticRoles() {
  RoleMap r;
  r.preset = "synthetic";
  r.pelvis = kPelvis;
  r.side[0].hip = kLHip;
  r.side[0].knee = kLKnee;
  r.side[0].ankle = kLAnkle;
  r.side[0].toe = kLToe;
  r.side[1].hip = kRHip;
  r.side[1].knee = kRKnee;
  r.side[1].ankle = kRAnkle;
  r.side[1].toe = kRToe;
  return r;
}

// A straight walk along Forward() (heading radians from +Y towards -X). Plant i (i >= 0) is the left
// foot for even i and the right foot for odd i; it puts the ankle above the footprint
// i * step_length along the heading, half a step width to its side, on ground height
// ground_rise * i. Each foot stays `stance` frames planted and `swing` frames in the air; the right
// foot runs half a cycle behind and starts planted on a plant i = -1 half a step behind the left
// foot. In the air the ankle moves with cosine easing horizontally, and its height is the straight
// line between the two stance heights plus swing_height * sin(pi s), s = k / (swing + 1) over the
// swing frames k = 1..swing; swing is odd so that s = 1/2 is sampled.
struct SyntheticWalk {
  double fps = 100.0;
  double step_length = 0.7;
  double step_width = 0.2;
  double swing_height = 0.1;
  double ground_rise = 0.0;
  double heading = 0.5;
  int stance = 61;
  int swing = 39;
  int steps = 8;  // Plants 0..steps-1 (plus the right foot's plant -1).

  Eigen::Vector3d Forward() const { return Eigen::Vector3d(-std::sin(heading), std::cos(heading), 0); }
  Eigen::Vector3d Left() const { return Eigen::Vector3d(-std::cos(heading), -std::sin(heading), 0); }
  int Cycle() const { return stance + swing; }
  int PlantStart(int i) const {
    return i < 0 ? 0 : (i / 2) * Cycle() + (i % 2) * (Cycle() / 2);
  }
  int PlantEnd(int i) const {
    return i < 0 ? PlantStart(1) - swing - 1 : PlantStart(i) + stance - 1;
  }
  int FrameCount() const { return PlantEnd(steps - 1) + 1; }
  Eigen::Vector3d Footprint(int i) const {
    const double side = (i % 2 == 0) ? 0.5 : -0.5;
    return i * step_length * Forward() + side * step_width * Left() +
           Eigen::Vector3d(0, 0, ground_rise * i);
  }

  // Ankle of foot 0 (left) or 1 (right) at frame f.
  Eigen::Vector3d Ankle(int foot, int f) const {
    const double pi = 3.14159265358979323846;
    const Eigen::Vector3d up(0, 0, kRestAnkleHeight);
    int i = foot == 0 ? 0 : -1;
    while (i + 2 < steps && f >= PlantStart(i + 2)) i += 2;
    if (f <= PlantEnd(i) || i + 2 >= steps) return Footprint(i) + up;
    const int n = PlantStart(i + 2) - PlantEnd(i);  // swing + 1
    const double s = double(f - PlantEnd(i)) / double(n);
    const double ease = 0.5 * (1.0 - std::cos(pi * s));
    Eigen::Vector3d p = Footprint(i) + ease * (Footprint(i + 2) - Footprint(i));
    p.z() = Footprint(i).z() + kRestAnkleHeight + s * (Footprint(i + 2).z() - Footprint(i).z()) +
            swing_height * std::sin(pi * s);
    return p;
  }

  // World positions [frame * kJointCount + joint].
  std::vector<Eigen::Vector3d> Positions() const {
    const int frames = FrameCount();
    std::vector<Eigen::Vector3d> out(size_t(frames) * kJointCount);
    const double speed = step_length * 2.0 / (double(Cycle()) / fps);
    for (int f = 0; f < frames; ++f) {
      Eigen::Vector3d* p = out.data() + size_t(f) * kJointCount;
      p[kPelvis] = speed * (f / fps) * Forward() +
                   Eigen::Vector3d(0, 0, 0.9 + 2.0 * ground_rise * f / Cycle());
      for (int foot = 0; foot < 2; ++foot) {
        const int hip = foot == 0 ? kLHip : kRHip;
        const Eigen::Vector3d ankle = Ankle(foot, f);
        p[hip] = p[kPelvis] + (foot == 0 ? 0.1 : -0.1) * Left() - Eigen::Vector3d(0, 0, 0.05);
        p[hip + 1] = 0.5 * (p[hip] + ankle) + 0.05 * Forward();
        p[hip + 2] = ankle;
        p[hip + 3] = ankle + 0.1 * Forward() - Eigen::Vector3d(0, 0, kRestToeDrop);
      }
    }
    return out;
  }
};

}  // namespace walktune::testing
