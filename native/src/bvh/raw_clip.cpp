#include "walktune/bvh/raw_clip.h"

namespace walktune::bvh {

// A linear scan: skeletons have tens of joints, and callers look names up once when they map roles,
// not per frame, so a map would cost more to build than it saves.
int RawClip::FindJoint(const std::string& name) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return int(i);
  return -1;
}

}  // namespace walktune::bvh
