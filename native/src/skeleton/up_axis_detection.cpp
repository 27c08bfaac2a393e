#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "axis_name.h"
#include "file_space_clip.h"
#include "walktune/skeleton/clip_import.h"

namespace walktune {
namespace detail {
namespace {

// A walker leans by a few degrees and a crouch by a few tens; below this the mean direction from the
// feet to the head no longer points along one file axis, and guessing one would be a silent error.
constexpr double kMinAgreement = 0.8;

const char* AxisName(int axis, bool negative) {
  static const char* kNames[2][3] = {{"X", "Y", "Z"}, {"-X", "-Y", "-Z"}};
  return kNames[negative ? 1 : 0][axis];
}

}  // namespace

UpAxisDetection DetectUpAxis(const FileSpaceClip& posed) {
  UpAxisDetection out;
  out.axis = "Y";
  out.rule = "default";
  const RoleMap& roles = posed.roles;
  const int top = roles.head >= 0 ? roles.head : roles.pelvis;
  const bool feet = roles.side[0].ankle >= 0 || roles.side[1].ankle >= 0;
  if (top < 0 || !feet) {
    out.warnings.push_back(
        "up axis not detected: no head or pelvis and no feet are mapped from the joint names; "
        "assuming Y (give the up axis if the file uses another)");
    return out;
  }
  // Per frame, the unit direction from the mean of the feet to the head; the mean over frames keeps
  // one stumble or lying frame from deciding.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int counted = 0;
  for (int f = 0; f < posed.posed_frames; ++f) {
    Eigen::Vector3d foot = Eigen::Vector3d::Zero();
    int n = 0;
    for (int s = 0; s < 2; ++s) {
      const LimbRoles& limb = roles.side[s];
      if (limb.ankle < 0) continue;
      foot += 0.5 * (posed.position(f, limb.ankle) + posed.foot_tips[size_t(f) * 2 + size_t(s)]);
      ++n;
    }
    const Eigen::Vector3d d = posed.position(f, top) - foot / double(n);
    if (d.norm() <= 0.0 || !std::isfinite(d.norm())) continue;
    sum += d.normalized();
    ++counted;
  }
  if (counted == 0) {
    out.warnings.push_back("up axis not detected: the head and the feet coincide on every frame; assuming Y");
    return out;
  }
  const Eigen::Vector3d mean = sum / double(counted);
  int axis = 0;
  mean.cwiseAbs().maxCoeff(&axis);
  out.agreement = std::abs(mean[axis]);
  const char* name = AxisName(axis, mean[axis] < 0.0);
  if (out.agreement < kMinAgreement) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "up axis ambiguous: the feet-to-head direction, averaged over frames, is only %.2f "
                  "along %s (%.2f, %.2f, %.2f); assuming Y (give the up axis)",
                  out.agreement, name, mean.x(), mean.y(), mean.z());
    out.warnings.push_back(text);
    return out;
  }
  out.axis = name;
  out.rule = "motion";
  return out;
}

}  // namespace detail

UpAxisDetection DetectUpAxis(const bvh::RawClip& clip) {
  return detail::DetectUpAxis(detail::PoseInFileSpace(clip));
}

std::string DefaultForwardAxis(const std::string& axis_up) {
  const Eigen::Vector3d up = detail::ParseAxisName(axis_up, "axis_up");
  // Rotating Blender's BVH default (forward -Z, up Y) about X until Y reaches `up`; X up has no such
  // rotation and keeps -Z, which is still perpendicular.
  if (up.y() > 0.5) return "-Z";
  if (up.y() < -0.5) return "Z";
  if (up.z() > 0.5) return "Y";
  if (up.z() < -0.5) return "-Y";
  return "-Z";
}

}  // namespace walktune
