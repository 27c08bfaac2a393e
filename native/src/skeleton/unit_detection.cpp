#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "axis_name.h"
#include "walktune/skeleton/clip_import.h"

namespace walktune {
namespace {

constexpr double kMillimetreMetres = 0.001;

// A standing adult is 1.2-2.2 m tall. The candidates' ranges in file units do not overlap
// (CMU 21-39, inches 47-87, cm 120-220, mm 1200-2200, m 1.2-2.2), so the first pass is unambiguous.
constexpr double kStrictMinHeight = 1.2, kStrictMaxHeight = 2.2;
// Children, crouching rest poses and skeletons without head end sites fall outside the strict range;
// a second, wider pass accepts them, and there the ranges overlap, so a preference is needed.
constexpr double kLooseMinHeight = 0.6, kLooseMaxHeight = 3.0;
constexpr double kTypicalHeight = 1.7;

struct Candidate {
  double metres_per_unit;
};
constexpr Candidate kCandidates[] = {
    {kCmuUnitMetres}, {kCentimetreMetres}, {kInchMetres}, {kMillimetreMetres}, {1.0}};

// cgspeed's CMU conversion has joints no other common layout has; when they are present the file is
// in CMU units unless that puts the subject far outside a human's size.
bool LooksLikeCmuCgspeed(const bvh::RawClip& clip) {
  int hits = 0;
  for (const bvh::RawJoint& j : clip.joints)
    if (j.name == "LHipJoint" || j.name == "RHipJoint" || j.name == "LowerBack") ++hits;
  return hits >= 2;
}

}  // namespace

double DetectUnitScale(const bvh::RawClip& clip, const std::string& axis_up) {
  const Eigen::Vector3d up = detail::ParseAxisName(axis_up, "axis_up");
  if (clip.joints.empty()) return 0.0;
  // Rest positions with identity rotations are running sums of offsets; end sites reach the top of
  // the head and the tips of the toes, which joints alone miss.
  std::vector<Eigen::Vector3d> rest(clip.joints.size());
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (size_t i = 0; i < clip.joints.size(); ++i) {
    const bvh::RawJoint& j = clip.joints[i];
    const bool valid_parent = j.parent >= 0 && size_t(j.parent) < i;
    rest[i] = (valid_parent ? rest[size_t(j.parent)] : Eigen::Vector3d::Zero()) + j.offset;
    const double h = rest[i].dot(up);
    low = std::min(low, h);
    high = std::max(high, h);
    if (j.has_end_site) {
      const double e = (rest[i] + j.end_site).dot(up);
      low = std::min(low, e);
      high = std::max(high, e);
    }
  }
  const double height_units = high - low;
  if (!(height_units > 0.0) || !std::isfinite(height_units)) return 0.0;

  for (const Candidate& c : kCandidates) {
    const double h = height_units * c.metres_per_unit;
    if (h >= kStrictMinHeight && h <= kStrictMaxHeight) return c.metres_per_unit;
  }
  if (LooksLikeCmuCgspeed(clip)) {
    const double h = height_units * kCmuUnitMetres;
    if (h >= kLooseMinHeight && h <= kLooseMaxHeight) return kCmuUnitMetres;
  }
  double best = 0.0, best_distance = std::numeric_limits<double>::infinity();
  for (const Candidate& c : kCandidates) {
    const double h = height_units * c.metres_per_unit;
    if (h < kLooseMinHeight || h > kLooseMaxHeight) continue;
    const double distance = std::abs(std::log(h / kTypicalHeight));
    if (distance < best_distance) {
      best_distance = distance;
      best = c.metres_per_unit;
    }
  }
  return best;
}

}  // namespace walktune
