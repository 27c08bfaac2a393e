#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "walktune/error.h"
#include "walktune/gait/gait_analysis.h"

namespace walktune {
namespace {

// A leading frame counts as "abrupt" when its change to the next frame is both large in absolute
// terms and many times the typical frame-to-frame change of the clip that follows. The absolute floor
// keeps a fast but real first movement; the ratio keeps the test independent of the frame rate and
// of how lively the motion is. The cgspeed T-pose jumps by tens of degrees / half a metre in one
// frame, where real motion moves a few degrees / centimetres per frame.
constexpr double kAbruptRatio = 6.0;
constexpr double kAbruptMinAngleRad = 5.0 * 3.14159265358979323846 / 180.0;  // Mean over joints.
constexpr double kAbruptMinDistanceM = 0.10;
// Frames looked at after the candidate to learn the typical change (about one second).
constexpr double kTypicalWindowSeconds = 1.0;

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  return values[mid];
}

// Returns the first frame f that is not empty and whose change to the next non-empty frame is not
// abrupt; change(a, b) measures the pose difference between frames a and b. Comparing with the next
// NON-EMPTY frame matters: the T-pose of cmu_07_12_brisk_walk.bvh is followed by an empty frame,
// and the two differ little (both are near the rest pose), while both differ a lot from the capture.
template <typename Change, typename IsEmpty>
int SkipLeadingFrames(int frame_count, double fps, double min_abrupt, Change change,
                      IsEmpty is_empty) {
  if (frame_count < 2) return 0;
  const int window = std::max(2, int(std::lround(kTypicalWindowSeconds * (fps > 0 ? fps : 120.0))));
  std::vector<double> later;
  int f = 0;
  // Never skip more than a handful of frames: beyond that the clip simply starts with fast motion.
  const int max_skip = std::min(frame_count - 1, 8);
  while (f < max_skip) {
    if (is_empty(f)) {
      ++f;
      continue;
    }
    int next = f + 1;
    while (next < frame_count && is_empty(next)) ++next;
    if (next >= frame_count) break;
    const double c = change(f, next);
    later.clear();
    for (int g = next; g + 1 < std::min(frame_count, next + 1 + window); ++g)
      if (!is_empty(g) && !is_empty(g + 1)) later.push_back(change(g, g + 1));
    const double typical = Median(later);
    if (c > min_abrupt && c > kAbruptRatio * typical) {
      ++f;
      continue;
    }
    break;
  }
  return f;
}

}  // namespace

int DetectFirstMotionFrame(const Skeleton& skeleton, const Motion& motion) {
  const int n = motion.joint_count;
  if (n <= 0 || motion.frame_count <= 0) return 0;
  if (motion.rotations.size() != size_t(motion.frame_count) * size_t(n))
    throw Error("DetectFirstMotionFrame: the motion holds " + std::to_string(motion.rotations.size()) +
                " rotations, expected frame_count x joint_count = " +
                std::to_string(size_t(motion.frame_count) * size_t(n)));
  if (skeleton.joint_count() != 0 && skeleton.joint_count() != n)
    throw Error("DetectFirstMotionFrame: the motion has " + std::to_string(n) +
                " joints per frame, the skeleton " + std::to_string(skeleton.joint_count()));
  // An empty frame: every non-root rotation is exactly the identity (all angles written as 0; no
  // captured pose is that exact). The T-pose itself is not empty (its arms carry converter angles),
  // which is why the abrupt-change test below is needed as well.
  auto is_empty = [&](int f) {
    if (n < 2) return false;
    for (int j = 1; j < n; ++j) {
      const Eigen::Quaterniond& q = motion.rotation(f, j);
      if (!(q.x() == 0.0 && q.y() == 0.0 && q.z() == 0.0)) return false;
    }
    return true;
  };
  // Mean rotation of the joints between two frames (the root included: the T-pose has the root
  // unrotated while the capture usually does not). The mean, not the largest: one joint glitching by
  // 20 degrees for a frame (cmu_05_01_walk.bvh's right foot at frame 1) is not a synthetic pose.
  auto change = [&](int f, int g) {
    double sum = 0.0;
    for (int j = 0; j < n; ++j) sum += motion.rotation(f, j).angularDistance(motion.rotation(g, j));
    return sum / n;
  };
  return SkipLeadingFrames(motion.frame_count, motion.fps, kAbruptMinAngleRad, change, is_empty);
}

int DetectFirstMotionFrame(const std::vector<Eigen::Vector3d>& positions, int joint_count,
                           int frame_count, double fps) {
  if (joint_count <= 0 || frame_count <= 0 ||
      positions.size() < size_t(frame_count) * size_t(joint_count))
    return 0;
  const Eigen::Vector3d* p = positions.data();
  const size_t n = size_t(joint_count);
  // Positions cannot tell an empty frame from a pose, so only the abrupt-change test applies; an
  // empty frame at the origin jumps to the real root position and is caught by it.
  auto is_empty = [](int) { return false; };
  auto change = [&](int f, int g) {
    double worst = 0.0;
    const Eigen::Vector3d* a = p + size_t(f) * n;
    const Eigen::Vector3d* b = p + size_t(g) * n;
    for (size_t j = 0; j < n; ++j) worst = std::max(worst, (b[j] - a[j]).squaredNorm());
    return std::sqrt(worst);
  };
  return SkipLeadingFrames(frame_count, fps, kAbruptMinDistanceM, change, is_empty);
}

}  // namespace walktune
