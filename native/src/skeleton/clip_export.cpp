#include <cmath>
#include <string>

#include "raw_clip_checks.h"
#include "walktune/error.h"
#include "walktune/skeleton/clip_import.h"

namespace walktune {
namespace {

void CheckExportInputs(const Skeleton& skeleton, const Motion& motion, const bvh::RawClip& layout,
                       double unit_scale, const Eigen::Matrix3d& conversion) {
  const std::string& src = layout.source;
  const int n = skeleton.joint_count();
  if (int(layout.joints.size()) != n)
    throw Error(src, 0, "layout has " + std::to_string(layout.joints.size()) +
                            " joints but the skeleton has " + std::to_string(n));
  const size_t un = size_t(n);
  if (skeleton.parents.size() != un || skeleton.rest_translations.size() != un ||
      skeleton.rest_rotations.size() != un || skeleton.has_end_site.size() != un ||
      skeleton.end_sites.size() != un)
    throw Error(src, 0, "skeleton arrays differ in length from its " + std::to_string(n) + " names");
  for (int i = 0; i < n; ++i) {
    if (layout.joints[i].name != skeleton.names[i] || layout.joints[i].parent != skeleton.parents[i])
      throw Error(src, 0, "layout joint " + std::to_string(i) + " '" + layout.joints[i].name +
                              "' does not match skeleton joint '" + skeleton.names[i] +
                              "' (name and parent must agree)");
  }
  if (motion.joint_count != n)
    throw Error(src, 0, "motion has " + std::to_string(motion.joint_count) +
                            " joints per frame but the skeleton has " + std::to_string(n));
  if (motion.frame_count < 0) throw Error(src, 0, "motion frame_count is negative");
  const size_t expected = size_t(motion.frame_count) * un;
  if (motion.translations.size() != expected || motion.rotations.size() != expected)
    throw Error(src, 0, "motion arrays hold " + std::to_string(motion.translations.size()) + " / " +
                            std::to_string(motion.rotations.size()) + " entries; expected " +
                            std::to_string(expected));
  if (!(std::isfinite(unit_scale) && unit_scale > 0.0))
    throw Error(src, 0, "unit_scale is " + std::to_string(unit_scale) + "; must be > 0 metres per unit");
  const double orthogonality = (conversion * conversion.transpose() - Eigen::Matrix3d::Identity()).norm();
  if (!(orthogonality < 1e-9) || !(conversion.determinant() > 0.0))
    throw Error(src, 0, "axis_conversion is not a rotation matrix");
}

}  // namespace

bvh::RawClip ExportClip(const Skeleton& skeleton, const Motion& motion, const bvh::RawClip& layout,
                        double unit_scale, const Eigen::Matrix3d& axis_conversion) {
  const std::vector<detail::JointChannelLayout> layouts = detail::CheckRawClipLayout(layout, true);
  CheckExportInputs(skeleton, motion, layout, unit_scale, axis_conversion);
  const int n = skeleton.joint_count();
  const Eigen::Matrix3d to_file = axis_conversion.transpose() / unit_scale;
  const Eigen::Quaterniond c(axis_conversion);
  const Eigen::Quaterniond c_inv = c.conjugate();

  bvh::RawClip out;
  out.source = layout.source;
  out.joints = layout.joints;
  int column = 0;
  for (int i = 0; i < n; ++i) {
    bvh::RawJoint& j = out.joints[i];
    j.offset = to_file * skeleton.rest_translations[i];
    j.has_end_site = skeleton.has_end_site[i];
    j.end_site = j.has_end_site ? Eigen::Vector3d(to_file * skeleton.end_sites[i]) : Eigen::Vector3d::Zero();
    j.first_channel = column;
    column += int(j.channels.size());
  }
  out.channel_count = column;
  out.frame_count = motion.frame_count;
  if (motion.fps > 0.0 && std::isfinite(motion.fps))
    out.frame_time = 1.0 / motion.fps;
  else if (layout.frame_time > 0.0 || motion.frame_count == 0)
    out.frame_time = layout.frame_time;
  else
    throw Error(layout.source, 0, "motion has no fps and the layout no Frame Time to fall back on");
  out.values.assign(size_t(motion.frame_count) * size_t(column), 0.0);

  // Each joint's previous angles are the hint for its next frame, so written curves stay continuous
  // (no 360 jumps, no flips to the alternate solution).
  std::vector<Eigen::Vector3d> previous(size_t(n), Eigen::Vector3d::Zero());
  for (int f = 0; f < motion.frame_count; ++f) {
    double* row = out.values.data() + size_t(f) * column;
    for (int i = 0; i < n; ++i) {
      const detail::JointChannelLayout& l = layouts[i];
      const size_t at = size_t(f) * n + i;
      if (l.has_position()) {
        const Eigen::Vector3d p = to_file * motion.translations[at];
        for (int a = 0; a < 3; ++a)
          if (l.position_column[a] >= 0) row[l.position_column[a]] = p[a];
      }
      if (l.rotation_count == 0) continue;
      // BVH has no rest orientation: the file rotation is the whole local rotation, in file axes.
      const Eigen::Quaterniond local = skeleton.rest_rotations[i] * motion.rotations[at];
      const Eigen::Quaterniond file_rotation = c_inv * local * c;
      const Eigen::Vector3d angles = f == 0 ? QuaternionToEuler(l.order, file_rotation)
                                            : QuaternionToEuler(l.order, file_rotation, previous[i]);
      previous[i] = angles;
      for (int k = 0; k < l.rotation_count; ++k) row[l.rotation_column[k]] = angles[k];
    }
  }
  return out;
}

}  // namespace walktune
