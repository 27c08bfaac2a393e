#pragma once

#include <string>
#include <vector>

#include "walktune/skeleton/roles.h"
#include "walktune/skeleton/skeleton.h"

namespace walktune {

// The w_j of eq. 1. Feet and hands move the most and are what a viewer reads a walk by, so by default
// they count more than the trunk; a joint belongs to a foot (hand) when it is an ankle (wrist) or
// below one.
struct JointWeightOptions {
  double body = 1.0;
  double feet = 3.0;
  double hands = 2.0;
  // When not empty: one weight per joint, replacing the three above.
  std::vector<double> per_joint;
};

// Weights per joint of `skeleton`. Throws walktune::Error when a weight is negative or not finite, when
// per_joint has the wrong size, or when every weight is zero.
std::vector<double> JointWeights(const Skeleton& skeleton, const RoleMap& roles, const JointWeightOptions& options = {});

}  // namespace walktune
