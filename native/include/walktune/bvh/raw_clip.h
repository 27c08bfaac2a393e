#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace walktune::bvh {

// One BVH channel kind.
enum class Channel { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };

// A joint as written in the file: names, offsets and channels exactly as read, in file units and axes.
struct RawJoint {
  std::string name;
  int parent = -1;                 // Index into RawClip::joints, -1 for the root. parent < own index.
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<Channel> channels;   // In file order; rotation channels compose in this order.
  bool has_end_site = false;
  Eigen::Vector3d end_site = Eigen::Vector3d::Zero();
  int first_channel = 0;           // Column of this joint's first channel in a motion row.
};

// Editable, validated-on-build clip data: the offline side (ozz's "raw" data).
struct RawClip {
  std::string source;              // File name used in messages ("" for in-memory text).
  std::vector<RawJoint> joints;    // Depth-first file order: parents before children.
  int frame_count = 0;
  double frame_time = 0.0;         // Seconds per frame.
  int channel_count = 0;           // Sum of joints[i].channels.size().
  std::vector<double> values;      // frame_count * channel_count, row-major by frame.

  double Value(int frame, int column) const { return values[size_t(frame) * channel_count + column]; }
  double fps() const { return frame_time > 0 ? 1.0 / frame_time : 0.0; }
  int FindJoint(const std::string& name) const;  // -1 if absent.
};

}  // namespace walktune::bvh
