#include "walktune/skeleton/clip_import.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "axis_name.h"
#include "file_space_clip.h"
#include "raw_clip_checks.h"
#include "walktune/error.h"

namespace walktune {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

void CheckGivenUnitScale(const bvh::RawClip& clip, double unit_scale) {
  if (!(std::isfinite(unit_scale) && unit_scale > 0.0))
    throw Error(clip.source, 0,
                "unit_scale is " + std::to_string(unit_scale) +
                    "; give metres per file unit (> 0), or 0 to detect it");
}

}  // namespace

ImportedClip ImportClip(const bvh::RawClip& clip, const ImportOptions& options) {
  const std::vector<detail::JointChannelLayout> layouts = detail::CheckRawClipLayout(clip, false);
  detail::CheckRawClipValues(clip);
  ImportedClip out;
  out.source = clip.source;
  if (options.unit_scale != 0.0) CheckGivenUnitScale(clip, options.unit_scale);
  // Posing the clip in its own axes and units is needed only for what is to be detected.
  const bool detect_up = options.axis_up.empty(), detect_unit = options.unit_scale == 0.0;
  detail::FileSpaceClip posed;
  if (detect_up || detect_unit) posed = detail::PoseInFileSpace(clip);
  if (detect_up) {
    out.up = detail::DetectUpAxis(posed);
    out.warnings = out.up.warnings;
  } else {
    out.up.axis = options.axis_up;
    out.up.rule = "given";
  }
  out.axis_up = out.up.axis;
  Eigen::Matrix3d conversion;
  try {
    out.axis_forward = options.axis_forward.empty() ? DefaultForwardAxis(out.axis_up) : options.axis_forward;
    conversion = AxisConversion(out.axis_forward, out.axis_up);
  } catch (const Error& e) {
    // Say which clip the bad options were given for, and when the up axis was not given, what it is.
    throw Error(clip.source, 0,
                e.message() + (detect_up ? " (axis_up " + out.axis_up + " was detected from the motion)" : ""));
  }
  out.axis_conversion = conversion;
  if (detect_unit) {
    out.units = detail::DetectUnits(posed, detail::ParseAxisName(out.axis_up, "axis_up"));
    if (out.units.metres_per_unit == 0.0) {
      char text[400];
      std::snprintf(text, sizeof text,
                    "cannot detect the unit scale: leg (thigh + shin) %.4g, pelvis height %.4g and "
                    "longest bone path %.4g file units fit no known unit (CMU 0.056444 m, cm, inch, mm, "
                    "m) for a human; give the unit scale explicitly",
                    out.units.leg_length_units, out.units.pelvis_height_units, out.units.span_units);
      throw Error(clip.source, 0, text);
    }
    out.warnings.insert(out.warnings.end(), out.units.warnings.begin(), out.units.warnings.end());
    out.unit_scale = out.units.metres_per_unit;
    out.unit_detected = true;
  } else {
    out.units.metres_per_unit = out.unit_scale = options.unit_scale;
    out.units.rule = "given";
  }
  const Eigen::Matrix3d to_core = conversion * out.unit_scale;

  const int n = int(clip.joints.size());
  Skeleton& sk = out.skeleton;
  sk.names.resize(n);
  sk.parents.resize(n);
  sk.rest_translations.resize(n);
  sk.rest_rotations.assign(n, Eigen::Quaterniond::Identity());
  sk.rotation_orders.resize(n);
  sk.has_end_site.resize(n);
  sk.end_sites.resize(n);
  for (int i = 0; i < n; ++i) {
    const bvh::RawJoint& j = clip.joints[i];
    sk.names[i] = j.name;
    sk.parents[i] = j.parent;
    sk.rest_translations[i] = to_core * j.offset;
    sk.rotation_orders[i] = layouts[i].order;
    sk.has_end_site[i] = j.has_end_site;
    sk.end_sites[i] = j.has_end_site ? Eigen::Vector3d(to_core * j.end_site) : Eigen::Vector3d::Zero();
  }

  // C R C^T for R = R_a1 R_a2 R_a3 equals the product of rotations about the converted axes C e_a,
  // so each channel's axis is converted once here rather than conjugating every frame's rotation.
  std::vector<Eigen::Vector3d> core_axes(size_t(n) * 3);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      core_axes[size_t(i) * 3 + k] =
          conversion * Eigen::Vector3d::Unit(RotationOrderAxis(layouts[i].order, k));

  Motion& m = out.motion;
  m.frame_count = clip.frame_count;
  m.joint_count = n;
  m.fps = clip.fps();
  m.translations.resize(size_t(clip.frame_count) * n);
  m.rotations.resize(size_t(clip.frame_count) * n);
  for (int f = 0; f < clip.frame_count; ++f) {
    const double* row = clip.values.data() + size_t(f) * clip.channel_count;
    Eigen::Vector3d* t = m.translations.data() + size_t(f) * n;
    Eigen::Quaterniond* r = m.rotations.data() + size_t(f) * n;
    for (int i = 0; i < n; ++i) {
      const detail::JointChannelLayout& l = layouts[i];
      if (l.has_position()) {
        // Position channels replace the OFFSET; an axis without a channel keeps the offset's value.
        Eigen::Vector3d p = clip.joints[i].offset;
        for (int a = 0; a < 3; ++a)
          if (l.position_column[a] >= 0) p[a] = row[l.position_column[a]];
        t[i] = to_core * p;
      } else {
        t[i] = sk.rest_translations[i];
      }
      Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
      for (int k = 0; k < l.rotation_count; ++k)
        q = q * Eigen::Quaterniond(
                    Eigen::AngleAxisd(row[l.rotation_column[k]] * kDegToRad, core_axes[size_t(i) * 3 + k]));
      r[i] = q.normalized();
    }
  }
  return out;
}

}  // namespace walktune
