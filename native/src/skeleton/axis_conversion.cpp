#include <cmath>
#include <string>

#include "axis_name.h"
#include "walktune/error.h"
#include "walktune/skeleton/clip_import.h"

namespace walktune {

// Blender's axis_conversion looks the pair up in a table of the 24 proper rotations; each entry is
// the rotation whose rows are (forward x up, forward, up) in file axes, because that is the only
// rotation taking forward to +Y and up to +Z. Building it directly gives the same matrices (the tests
// compare against a table printed by Blender itself) without carrying the table.
Eigen::Matrix3d AxisConversion(const std::string& axis_forward, const std::string& axis_up) {
  const Eigen::Vector3d forward = detail::ParseAxisName(axis_forward, "axis_forward");
  const Eigen::Vector3d up = detail::ParseAxisName(axis_up, "axis_up");
  if (std::abs(forward.dot(up)) > 0.5)
    throw Error("axis_forward '" + axis_forward + "' and axis_up '" + axis_up +
                "' lie on the same axis; forward and up must be different axes");
  Eigen::Matrix3d m;
  m.row(0) = forward.cross(up).transpose();
  m.row(1) = forward.transpose();
  m.row(2) = up.transpose();
  return m;
}

}  // namespace walktune
