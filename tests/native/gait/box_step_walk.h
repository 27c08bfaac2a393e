#pragma once

// A walk that steps up onto a raised block with both feet and down again, for the plants the flat
// SyntheticWalk cannot make: a brief double stance on the block, and swings that mostly rise or drop.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "synthetic_walk.h"

namespace walktune::testing {

// One plant: the ankle rests above `ground` (a point on the surface) from frame `start` to `end`.
struct Plant {
  int foot;  // 0 left, 1 right.
  int start, end;
  Eigen::Vector3d ground;
};

// Plants given per foot in time order; between two plants of a foot the ankle moves with cosine
// easing horizontally and, vertically, from one level to the other (eased, over half the swing) plus
// `clearance` * sin(pi s), s the swing's phase. Walks along +Y on the synthetic skeleton.
struct PlantedWalk {
  double fps = 120.0;
  double clearance = 0.08;
  std::vector<Plant> plants;

  int FrameCount() const {
    int last = 0;
    for (const Plant& p : plants) last = std::max(last, p.end);
    return last + 1;
  }

  Eigen::Vector3d Ankle(int foot, int f) const {
    const double pi = 3.14159265358979323846;
    const Eigen::Vector3d up(0, 0, kRestAnkleHeight);
    const Plant* before = nullptr;
    const Plant* after = nullptr;
    for (const Plant& p : plants) {
      if (p.foot != foot) continue;
      if (p.start <= f) before = &p;
      if (p.start > f && !after) after = &p;
    }
    if (!before) return after->ground + up;
    if (f <= before->end || !after) return before->ground + up;
    const double s = double(f - before->end) / double(after->start - before->end);
    const double ease = 0.5 * (1.0 - std::cos(pi * s));
    Eigen::Vector3d p = before->ground + ease * (after->ground - before->ground) + up;
    // A foot stepping up rises in the first half of the swing and one stepping down drops in the
    // second, so that it lands from above, as over the edge of a block.
    const double rise = after->ground.z() - before->ground.z();
    const double change = rise > 0.0 ? std::min(1.0, 2.0 * s) : std::max(0.0, 2.0 * s - 1.0);
    p.z() = before->ground.z() + kRestAnkleHeight + rise * 0.5 * (1.0 - std::cos(pi * change)) +
            clearance * std::sin(pi * s);
    return p;
  }

  // World positions [frame * kJointCount + joint]: the pelvis 0.9 m above the mean of the ankles.
  std::vector<Eigen::Vector3d> Positions() const {
    const int frames = FrameCount();
    const Eigen::Vector3d forward = Eigen::Vector3d::UnitY(), left = -Eigen::Vector3d::UnitX();
    std::vector<Eigen::Vector3d> out(size_t(frames) * kJointCount);
    for (int f = 0; f < frames; ++f) {
      Eigen::Vector3d* p = out.data() + size_t(f) * kJointCount;
      const Eigen::Vector3d l = Ankle(0, f), r = Ankle(1, f);
      p[kPelvis] = 0.5 * (l + r) + Eigen::Vector3d(0, 0, 0.85);
      for (int foot = 0; foot < 2; ++foot) {
        const int hip = foot == 0 ? kLHip : kRHip;
        const Eigen::Vector3d ankle = foot == 0 ? l : r;
        p[hip] = p[kPelvis] + (foot == 0 ? 0.1 : -0.1) * left - Eigen::Vector3d(0, 0, 0.05);
        p[hip + 1] = 0.5 * (p[hip] + ankle) + 0.05 * forward;
        p[hip + 2] = ankle;
        p[hip + 3] = ankle + 0.1 * forward - Eigen::Vector3d(0, 0, kRestToeDrop);
      }
    }
    return out;
  }
};

// Walks up to a block `height` high, puts the left foot on it, brings the right foot up beside it for
// a double stance of `brief_seconds`, steps the right foot down beyond the block `down_reach` m
// ahead of where it stood, then the left, and walks on. Swings onto and off the block take `swing_seconds`.
inline PlantedWalk BoxStepWalk(double height, double brief_seconds, double down_reach,
                               double swing_seconds = 0.45) {
  PlantedWalk w;
  const int stance = int(std::lround(0.6 * w.fps)), swing = int(std::lround(0.4 * w.fps));
  const int box_swing = int(std::lround(swing_seconds * w.fps));
  const int brief = int(std::lround(brief_seconds * w.fps));
  auto at = [](double x, double y, double z) { return Eigen::Vector3d(x, y, z); };
  const double lx = 0.1, rx = -0.1;
  // Floor: L at 0.0 and R at 0.35 (the right foot starts mid-stance), L at 0.7; R then stops at
  // the block's face (1.0); the block's top runs from y = 1.05 to 1.5.
  w.plants.push_back({0, 0, stance - 1, at(lx, 0.0, 0)});
  w.plants.push_back({1, 0, stance / 2 + stance - 1, at(rx, 0.35, 0)});
  const int l1 = stance + swing;
  w.plants.push_back({0, l1, l1 + stance - 1, at(lx, 0.7, 0)});
  // The right foot reaches the block's face and leaves it once the left foot is on the block.
  const int r1 = w.plants[1].end + 1 + swing;
  const int l2 = w.plants[2].end + 1 + box_swing;
  const int settle = int(std::lround(0.05 * w.fps));
  w.plants.push_back({1, r1, l2 + settle, at(rx, 1.0, 0)});
  // Up beside the left foot, a brief double stance on the block, then down ahead of it.
  const int r2 = l2 + settle + 1 + box_swing;
  w.plants.push_back({1, r2, r2 + brief - 1, at(rx, 1.25, height)});
  const int r3 = r2 + brief + box_swing;
  // The left foot stays on the block until the right one is down, then follows it.
  const int l2_end = r3 + settle;
  w.plants.push_back({0, l2, l2_end, at(lx, 1.2, height)});
  const int l3 = l2_end + 1 + box_swing;
  w.plants.push_back({1, r3, l3 + settle, at(rx, 1.25 + down_reach, 0)});
  w.plants.push_back({0, l3, l3 + stance - 1, at(lx, 1.6 + down_reach, 0)});
  const int r4 = l3 + settle + 1 + swing;
  w.plants.push_back({1, r4, r4 + stance - 1, at(rx, 2.0 + down_reach, 0)});
  std::sort(w.plants.begin(), w.plants.end(), [](const Plant& a, const Plant& b) { return a.start < b.start; });
  return w;
}

}  // namespace walktune::testing
