#include "raw_clip_checks.h"

#include <cmath>
#include <string>

#include "walktune/error.h"

namespace walktune::detail {
namespace {

RotationOrder OrderFromAxes(const int axes[3]) {
  static const RotationOrder kOrders[] = {RotationOrder::kXYZ, RotationOrder::kXZY,
                                          RotationOrder::kYXZ, RotationOrder::kYZX,
                                          RotationOrder::kZXY, RotationOrder::kZYX};
  for (RotationOrder o : kOrders)
    if (RotationOrderAxis(o, 0) == axes[0] && RotationOrderAxis(o, 1) == axes[1] &&
        RotationOrderAxis(o, 2) == axes[2])
      return o;
  return RotationOrder::kZYX;
}

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

std::vector<JointChannelLayout> CheckRawClipLayout(const bvh::RawClip& clip, bool columns_from_layout) {
  const std::string& src = clip.source;
  if (clip.joints.empty()) throw Error(src, 0, "clip has no joints");
  std::vector<JointChannelLayout> layouts(clip.joints.size());
  int column = 0;
  for (size_t i = 0; i < clip.joints.size(); ++i) {
    const bvh::RawJoint& j = clip.joints[i];
    const std::string where = "joint " + std::to_string(i) + " '" + j.name + "'";
    if (i == 0 && j.parent != -1)
      throw Error(src, 0, where + " is the first joint and must be a root (parent -1), has parent " +
                              std::to_string(j.parent));
    if (j.parent < -1 || j.parent >= int(i))
      throw Error(src, 0, where + " has parent " + std::to_string(j.parent) +
                              "; joints must be in depth-first order with parents before children");
    if (!Finite(j.offset)) throw Error(src, 0, where + " has a non-finite OFFSET");
    if (j.has_end_site && !Finite(j.end_site)) throw Error(src, 0, where + " has a non-finite End Site");
    if (!columns_from_layout && j.first_channel != column)
      throw Error(src, 0, where + " has first_channel " + std::to_string(j.first_channel) +
                              " but its channels start at column " + std::to_string(column));
    JointChannelLayout& l = layouts[i];
    bool seen[6] = {false, false, false, false, false, false};
    int axes[3] = {-1, -1, -1};
    for (size_t c = 0; c < j.channels.size(); ++c) {
      const int kind = int(j.channels[c]);
      if (kind < 0 || kind > 5) throw Error(src, 0, where + " has an unknown channel kind");
      if (seen[kind]) throw Error(src, 0, where + " lists the same channel twice");
      seen[kind] = true;
      if (kind < 3) {
        l.position_column[kind] = column + int(c);
      } else {
        axes[l.rotation_count] = kind - 3;
        l.rotation_column[l.rotation_count] = column + int(c);
        ++l.rotation_count;
      }
    }
    // Absent axes go last with angle zero, so that the present channels compose in file order.
    for (int axis = 0, n = l.rotation_count; axis < 3 && n < 3; ++axis) {
      bool present = false;
      for (int k = 0; k < l.rotation_count; ++k) present = present || axes[k] == axis;
      if (!present) axes[n++] = axis;
    }
    l.order = l.rotation_count == 0 ? RotationOrder::kZYX : OrderFromAxes(axes);
    column += int(j.channels.size());
  }
  if (!columns_from_layout && clip.channel_count != column)
    throw Error(src, 0, "channel_count is " + std::to_string(clip.channel_count) +
                            " but the joints' CHANNELS add up to " + std::to_string(column));
  return layouts;
}

void CheckRawClipValues(const bvh::RawClip& clip) {
  const std::string& src = clip.source;
  if (clip.frame_count < 0)
    throw Error(src, 0, "frame_count is " + std::to_string(clip.frame_count) + "; must be >= 0");
  if (clip.frame_count > 0 && !(std::isfinite(clip.frame_time) && clip.frame_time > 0.0))
    throw Error(src, 0, "Frame Time is " + std::to_string(clip.frame_time) +
                            "; must be a positive number of seconds");
  const size_t expected = size_t(clip.frame_count) * size_t(clip.channel_count);
  if (clip.values.size() != expected)
    throw Error(src, 0, "motion has " + std::to_string(clip.values.size()) + " values; expected " +
                            std::to_string(clip.frame_count) + " frames x " +
                            std::to_string(clip.channel_count) + " channels = " +
                            std::to_string(expected));
  for (size_t n = 0; n < expected; ++n)
    if (!std::isfinite(clip.values[n]))
      throw Error(src, 0, "motion value at frame " + std::to_string(n / size_t(clip.channel_count)) +
                              ", column " + std::to_string(n % size_t(clip.channel_count)) +
                              " is not a finite number");
}

}  // namespace walktune::detail
