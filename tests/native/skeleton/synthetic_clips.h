#pragma once

// Raw clips built in code, so that import and export are tested without a BVH parser.

#include <random>
#include <string>
#include <vector>

#include "walktune/bvh/raw_clip.h"

namespace walktune::testing {

using bvh::Channel;

inline void AddJoint(bvh::RawClip* clip, const std::string& name, int parent, Eigen::Vector3d offset,
                     std::vector<Channel> channels) {
  bvh::RawJoint j;
  j.name = name;
  j.parent = parent;
  j.offset = offset;
  j.channels = std::move(channels);
  j.first_channel = clip->channel_count;
  clip->channel_count += int(j.channels.size());
  clip->joints.push_back(j);
}

// A small figure in centimetres, Y up, with the layouts found in the wild: a 6-channel root, Z Y X,
// Z X Y and X Y Z joints, a joint with its own position channels, a joint with only two rotation
// channels, one without channels, and end sites. Values are random but seeded.
inline bvh::RawClip MixedLayoutClip(int frame_count, unsigned seed) {
  bvh::RawClip clip;
  clip.source = "mixed_layout";
  const std::vector<Channel> zyx = {Channel::kZrotation, Channel::kYrotation, Channel::kXrotation};
  const std::vector<Channel> zxy = {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};
  const std::vector<Channel> xyz = {Channel::kXrotation, Channel::kYrotation, Channel::kZrotation};
  AddJoint(&clip, "Hips", -1, {0, 95, 0},
           {Channel::kXposition, Channel::kYposition, Channel::kZposition, Channel::kZrotation,
            Channel::kYrotation, Channel::kXrotation});
  AddJoint(&clip, "LeftUpLeg", 0, {9, -4, 0}, zyx);
  AddJoint(&clip, "LeftLeg", 1, {0, -44, 0}, xyz);
  AddJoint(&clip, "LeftFoot", 2, {0, -42, 0}, {Channel::kYrotation, Channel::kXrotation});
  clip.joints.back().has_end_site = true;
  clip.joints.back().end_site = {0, -5, 14};
  AddJoint(&clip, "Spine", 0, {0, 10, -1}, zxy);
  AddJoint(&clip, "Chest", 4, {0, 18, 0}, {});
  AddJoint(&clip, "Head", 5, {0, 30, 2},
           {Channel::kXrotation, Channel::kZrotation, Channel::kYrotation, Channel::kXposition,
            Channel::kYposition, Channel::kZposition});
  clip.joints.back().has_end_site = true;
  clip.joints.back().end_site = {0, 22, 0};
  AddJoint(&clip, "LeftArm", 5, {17, 12, 0}, {Channel::kYrotation, Channel::kZrotation, Channel::kXrotation});
  clip.joints.back().has_end_site = true;
  clip.joints.back().end_site = {28, 0, 0};

  clip.frame_count = frame_count;
  clip.frame_time = 1.0 / 120.0;
  clip.values.resize(size_t(frame_count) * clip.channel_count);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(-170.0, 170.0), position(-20.0, 20.0);
  for (int f = 0; f < frame_count; ++f) {
    for (const bvh::RawJoint& j : clip.joints) {
      for (size_t c = 0; c < j.channels.size(); ++c) {
        const bool is_position = int(j.channels[c]) < 3;
        double v = is_position ? position(rng) : angle(rng);
        if (is_position) v += j.offset[int(j.channels[c])];
        clip.values[size_t(f) * clip.channel_count + j.first_channel + c] = v;
      }
    }
  }
  return clip;
}

}  // namespace walktune::testing
