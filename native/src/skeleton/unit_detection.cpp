#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "axis_name.h"
#include "file_space_clip.h"
#include "walktune/skeleton/clip_import.h"

namespace walktune {
namespace detail {
namespace {

constexpr double kMillimetreMetres = 0.001;
constexpr double kCandidates[] = {kCmuUnitMetres, kCentimetreMetres, kInchMetres, kMillimetreMetres, 1.0};

// What each rule measures on a person, in metres: a typical value and the range accepted (children
// to tall adults, crouching included for the pelvis). A value takes the candidate unit nearest, on a
// log scale, to the typical size; the ranges are wider than the ratio between neighbouring candidates
// (2.2 for CMU units and inches), so an unusual subject still fits, and the other rules check it.
struct Rule {
  const char* name;
  double typical_m, min_m, max_m;
};
constexpr Rule kLegRule = {"leg", 0.8, 0.45, 1.3};
constexpr Rule kPelvisRule = {"pelvis", 0.9, 0.45, 1.5};
constexpr Rule kSpanRule = {"span", 2.1, 1.0, 3.0};

// Metres per unit making `units` fit the rule, 0 when no candidate does.
double FitUnit(const Rule& rule, double units) {
  if (!(units > 0.0) || !std::isfinite(units)) return 0.0;
  double best = 0.0, best_distance = std::numeric_limits<double>::infinity();
  for (double c : kCandidates) {
    const double m = units * c;
    if (m < rule.min_m || m > rule.max_m) continue;
    const double distance = std::abs(std::log(m / rule.typical_m));
    if (distance < best_distance) {
      best_distance = distance;
      best = c;
    }
  }
  return best;
}

// Length of each joint's bone from its parent, in file units. A joint whose position channels move
// (the travel of a hips joint under a static root) has no fixed bone; its length counts as 0.
std::vector<double> BoneLengths(const ImportedClip& c) {
  const int n = c.skeleton.joint_count();
  const Motion& m = c.motion;
  std::vector<double> out(static_cast<size_t>(n), 0.0);
  for (int j = 0; j < n; ++j) {
    if (m.frame_count == 0) {
      out[size_t(j)] = c.skeleton.rest_translations[size_t(j)].norm();
      continue;
    }
    // Position channels replace the OFFSET, so the motion's translation is the bone.
    const Eigen::Vector3d first = m.translation(0, j);
    double drift = 0.0;
    for (int f = 1; f < m.frame_count; ++f) drift = std::max(drift, (m.translation(f, j) - first).norm());
    out[size_t(j)] = drift <= 1e-4 * first.norm() ? first.norm() : 0.0;
  }
  return out;
}

// Sum of bone lengths from `from` up to its ancestor `to`; negative when `to` is not above it.
double ChainLength(const ImportedClip& c, const std::vector<double>& bones, int from, int to) {
  double sum = 0.0;
  for (int j = from; j >= 0; j = c.skeleton.parents[size_t(j)]) {
    if (j == to) return sum;
    sum += bones[size_t(j)];
  }
  return -1.0;
}

double LegLength(const FileSpaceClip& posed, const std::vector<double>& bones) {
  double sum = 0.0;
  int legs = 0;
  for (const LimbRoles& limb : posed.roles.side) {
    if (limb.hip < 0 || limb.knee < 0 || limb.ankle < 0) continue;
    const double thigh = ChainLength(posed.clip, bones, limb.knee, limb.hip);
    const double shin = ChainLength(posed.clip, bones, limb.ankle, limb.knee);
    if (!(thigh > 0.0) || !(shin > 0.0)) continue;
    sum += thigh + shin;
    ++legs;
  }
  return legs > 0 ? sum / legs : 0.0;
}

double PelvisHeight(const FileSpaceClip& posed, const Eigen::Vector3d& up) {
  const RoleMap& roles = posed.roles;
  if (roles.pelvis < 0) return 0.0;
  std::vector<double> heights;
  for (int f = 0; f < posed.posed_frames; ++f) {
    double low = std::numeric_limits<double>::infinity();
    for (int s = 0; s < 2; ++s) {
      const LimbRoles& limb = roles.side[s];
      if (limb.ankle < 0) continue;
      low = std::min(low, posed.position(f, limb.ankle).dot(up));
      if (limb.toe >= 0) low = std::min(low, posed.position(f, limb.toe).dot(up));
      low = std::min(low, posed.foot_tips[size_t(f) * 2 + size_t(s)].dot(up));
    }
    if (std::isfinite(low)) heights.push_back(posed.position(f, roles.pelvis).dot(up) - low);
  }
  if (heights.empty()) return 0.0;
  std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
  return std::max(0.0, heights[heights.size() / 2]);
}

// Longest leaf-to-leaf path: per joint the deepest path below it, children before parents (they
// come after them in the flat order), and at each joint the two deepest branches joined.
double Span(const ImportedClip& c, const std::vector<double>& bones) {
  const Skeleton& sk = c.skeleton;
  const int n = sk.joint_count();
  std::vector<double> deepest(size_t(n), 0.0), second(size_t(n), 0.0);
  for (int j = 0; j < n; ++j)
    if (sk.has_end_site[size_t(j)]) deepest[size_t(j)] = sk.end_sites[size_t(j)].norm();
  double best = 0.0;
  for (int j = n - 1; j >= 0; --j) {
    best = std::max(best, deepest[size_t(j)] + second[size_t(j)]);
    const int p = sk.parents[size_t(j)];
    if (p < 0) continue;
    const double branch = deepest[size_t(j)] + bones[size_t(j)];
    if (branch > deepest[size_t(p)]) {
      second[size_t(p)] = deepest[size_t(p)];
      deepest[size_t(p)] = branch;
    } else if (branch > second[size_t(p)]) {
      second[size_t(p)] = branch;
    }
  }
  return best;
}

const char* UnitName(double metres_per_unit) {
  if (metres_per_unit == kCmuUnitMetres) return "CMU units";
  if (metres_per_unit == kCentimetreMetres) return "cm";
  if (metres_per_unit == kInchMetres) return "inches";
  if (metres_per_unit == kMillimetreMetres) return "mm";
  return "m";
}

}  // namespace

UnitDetection DetectUnits(const FileSpaceClip& posed, const Eigen::Vector3d& up) {
  UnitDetection out;
  const std::vector<double> bones = BoneLengths(posed.clip);
  out.leg_length_units = LegLength(posed, bones);
  out.pelvis_height_units = posed.clip.motion.frame_count > 0 ? PelvisHeight(posed, up) : 0.0;
  out.span_units = Span(posed.clip, bones);

  struct Measured {
    const Rule* rule;
    double units, fit;
  };
  const Measured measured[] = {{&kLegRule, out.leg_length_units, FitUnit(kLegRule, out.leg_length_units)},
                               {&kPelvisRule, out.pelvis_height_units,
                                FitUnit(kPelvisRule, out.pelvis_height_units)},
                               {&kSpanRule, out.span_units, FitUnit(kSpanRule, out.span_units)}};
  const Measured* chosen = nullptr;
  for (const Measured& m : measured)
    if (m.fit > 0.0) {
      chosen = &m;
      break;
    }
  if (!chosen) return out;
  out.metres_per_unit = chosen->fit;
  out.rule = chosen->rule->name;
  // The span of a figure without end sites, or with long fingers, is only a fallback: it checks
  // nothing when a leg was measured. The pelvis checks the leg.
  for (const Measured& m : measured) {
    if (&m == chosen || m.units <= 0.0) continue;
    if (m.rule == &kSpanRule && chosen->rule != &kSpanRule) continue;
    if (m.fit == chosen->fit) continue;
    char text[400];
    std::snprintf(text, sizeof text,
                  "unit evidence disagrees: the %s (%.4g file units) gives %s (%.2f m), the %s (%.4g file "
                  "units) gives %s; using %s from the %s (give the unit scale if this is wrong)",
                  chosen->rule->name, chosen->units, UnitName(chosen->fit), chosen->units * chosen->fit,
                  m.rule->name, m.units, m.fit > 0.0 ? UnitName(m.fit) : "no human size",
                  UnitName(chosen->fit), chosen->rule->name);
    out.warnings.push_back(text);
  }
  return out;
}

}  // namespace detail

UnitDetection DetectUnits(const bvh::RawClip& clip, const std::string& axis_up) {
  const detail::FileSpaceClip posed = detail::PoseInFileSpace(clip);
  const std::string up = axis_up.empty() ? detail::DetectUpAxis(posed).axis : axis_up;
  return detail::DetectUnits(posed, detail::ParseAxisName(up, "axis_up"));
}

}  // namespace walktune
