#include "walktune/skeleton/skeleton.h"

namespace walktune {

// A linear scan: skeletons have tens of joints and names are looked up when roles are mapped, not
// per frame, so an index would cost more to build than it saves.
int Skeleton::Find(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return int(i);
  return -1;
}

}  // namespace walktune
