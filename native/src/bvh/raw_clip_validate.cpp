#include "walktune/bvh/raw_clip_validate.h"

#include <cmath>
#include <string>
#include <unordered_set>
#include <vector>

#include "walktune/bvh/bvh_limits.h"

namespace walktune::bvh {
namespace {

// A name must survive being written as one whitespace-separated BVH token.
bool IsBvhWord(const std::string& name) {
  if (name.empty()) return false;
  for (const char c : name) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u <= 0x20 || u == 0x7f || c == '{' || c == '}') return false;
  }
  return true;
}

bool Finite(const Eigen::Vector3d& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

}  // namespace

void ValidateRawClip(const RawClip& clip) {
  const auto fail = [&](const std::string& message) { throw Error(clip.source, 0, message); };
  if (clip.joints.empty()) fail("clip has no joints");
  if (clip.joints.size() > size_t(kMaxBvhJoints))
    fail("clip has " + std::to_string(clip.joints.size()) + " joints (at most " +
         std::to_string(kMaxBvhJoints) + ")");

  std::unordered_set<std::string> names;
  std::vector<int> open;  // Ancestors of the joint being checked, root first.
  int column = 0;
  for (size_t i = 0; i < clip.joints.size(); ++i) {
    const RawJoint& j = clip.joints[i];
    const std::string who = "joint " + std::to_string(i) + " ('" + j.name + "')";
    if (!IsBvhWord(j.name)) fail(who + " has a name that is empty or holds whitespace or braces");
    if (!names.insert(j.name).second) fail(who + " repeats a joint name");
    if (i == 0) {
      if (j.parent != -1) fail(who + " is first and must be the root (parent -1)");
    } else {
      if (j.parent == -1) fail(who + " is a second root; BVH holds one skeleton");
      if (j.parent < 0 || size_t(j.parent) >= i)
        fail(who + " has parent " + std::to_string(j.parent) + "; a parent must come before its child");
      while (!open.empty() && open.back() != j.parent) open.pop_back();
      if (open.empty())
        fail(who + " is not in depth-first order: its parent " + std::to_string(j.parent) +
             " was closed by an earlier sibling branch");
    }
    open.push_back(int(i));
    if (!Finite(j.offset)) fail(who + " has a non-finite offset");
    if (j.has_end_site && !Finite(j.end_site)) fail(who + " has a non-finite End Site offset");
    if (j.channels.size() > 6) fail(who + " has more than 6 channels");
    for (size_t a = 0; a < j.channels.size(); ++a)
      for (size_t b = a + 1; b < j.channels.size(); ++b)
        if (j.channels[a] == j.channels[b]) fail(who + " lists a channel twice");
    if (j.first_channel != column)
      fail(who + " has first_channel " + std::to_string(j.first_channel) + ", expected " +
           std::to_string(column) + " (the sum of the channels before it)");
    column += int(j.channels.size());
  }
  if (clip.channel_count != column)
    fail("channel_count is " + std::to_string(clip.channel_count) + " but the joints have " +
         std::to_string(column) + " channels");
  if (clip.frame_count < 0 || clip.frame_count > kMaxBvhFrames)
    fail("frame_count " + std::to_string(clip.frame_count) + " is out of range");
  if (!(std::isfinite(clip.frame_time) && clip.frame_time > 0.0))
    fail("frame_time must be a finite positive number of seconds");
  const size_t expected = size_t(clip.frame_count) * size_t(clip.channel_count);
  if (clip.values.size() != expected)
    fail("values holds " + std::to_string(clip.values.size()) + " numbers, expected frame_count * " +
         "channel_count = " + std::to_string(expected));
  for (size_t k = 0; k < clip.values.size(); ++k)
    if (!std::isfinite(clip.values[k]))
      fail("non-finite value at frame " + std::to_string(k / size_t(clip.channel_count)) +
           ", column " + std::to_string(k % size_t(clip.channel_count)));
}

}  // namespace walktune::bvh
