#pragma once

#include <string>

#include <Eigen/Core>

#include "walktune/error.h"

namespace walktune::detail {

// Parses an axis name ("X", "-Y", ...) into a signed unit vector; `field` names the option in the
// message, so that a user sees which setting to fix.
inline Eigen::Vector3d ParseAxisName(const std::string& name, const char* field) {
  std::string s = name;
  double sign = 1.0;
  if (!s.empty() && (s[0] == '-' || s[0] == '+')) {
    sign = s[0] == '-' ? -1.0 : 1.0;
    s = s.substr(1);
  }
  int axis = -1;
  if (s == "X" || s == "x") axis = 0;
  if (s == "Y" || s == "y") axis = 1;
  if (s == "Z" || s == "z") axis = 2;
  if (axis < 0)
    throw Error(std::string(field) + " is '" + name + "'; expected one of X Y Z -X -Y -Z");
  return sign * Eigen::Vector3d::Unit(axis);
}

}  // namespace walktune::detail
