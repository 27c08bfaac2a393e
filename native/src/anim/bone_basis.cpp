#include "walktune/anim/bone_basis.h"

#include <cmath>
#include <vector>

namespace walktune {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

// Axis indices (first, second, third applied) of an Euler mode and the sign of its permutation.
struct EulerAxes {
  int i, j, k;
  double e;
};

EulerAxes AxesOf(BasisMode mode) {
  switch (mode) {
    case BasisMode::kXYZ: return {0, 1, 2, 1.0};
    case BasisMode::kXZY: return {0, 2, 1, -1.0};
    case BasisMode::kYXZ: return {1, 0, 2, -1.0};
    case BasisMode::kYZX: return {1, 2, 0, 1.0};
    case BasisMode::kZXY: return {2, 0, 1, 1.0};
    case BasisMode::kZYX: return {2, 1, 0, -1.0};
    case BasisMode::kQuaternion: break;
  }
  return {0, 1, 2, 1.0};
}

// Principal Euler angles of a rotation matrix; at gimbal lock the whole turn goes on the first axis,
// as Blender's own matrix-to-Euler conversion does.
void MatrixToEuler(const Eigen::Matrix3d& m, const EulerAxes& ax, double out[3]) {
  const double m_ii = m(ax.i, ax.i), m_ji = m(ax.j, ax.i);
  // Entries of a rotation matrix are bounded by 1, so the plain formula cannot overflow (hypot is slower).
  const double cos_b = std::sqrt(m_ii * m_ii + m_ji * m_ji);
  double a, c;
  const double b = std::atan2(-ax.e * m(ax.k, ax.i), cos_b);
  if (cos_b < 1e-9) {
    a = std::atan2(-ax.e * m(ax.j, ax.k), m(ax.j, ax.j));
    c = 0.0;
  } else {
    a = std::atan2(ax.e * m(ax.k, ax.j), m(ax.k, ax.k));
    c = std::atan2(ax.e * m_ji, m_ii);
  }
  out[ax.i] = a;
  out[ax.j] = b;
  out[ax.k] = c;
}

}  // namespace

bool BoneBasisJob::Validate() const {
  if (frame_count < 0 || joint_count < 0) return false;
  if (frame_count == 0 || joint_count == 0) return true;
  return rotations_wxyz != nullptr && to_bone != nullptr && modes != nullptr && out != nullptr;
}

bool BoneBasisJob::Run() const {
  if (!Validate()) return false;
  // Per joint: the previous frame's output and raw angles, for continuity across frames.
  std::vector<double> previous(static_cast<size_t>(joint_count) * 4, 0.0);
  std::vector<double> previous_raw(static_cast<size_t>(joint_count) * 3, 0.0);
  std::vector<double> unwrap(static_cast<size_t>(joint_count) * 3, 0.0);
  std::vector<EulerAxes> axes(static_cast<size_t>(joint_count));
  for (int j = 0; j < joint_count; ++j) axes[size_t(j)] = AxesOf(modes[j]);
  for (int f = 0; f < frame_count; ++f) {
    for (int j = 0; j < joint_count; ++j) {
      const size_t n = size_t(f) * joint_count + j;
      const double* q = rotations_wxyz + 4 * n;
      // Conjugating by a rotation keeps w and rotates the vector part.
      const Eigen::Vector3d v = to_bone[j] * Eigen::Vector3d(q[1], q[2], q[3]);
      float* o = out + 4 * n;
      double* prev = previous.data() + 4 * size_t(j);
      if (modes[j] == BasisMode::kQuaternion) {
        double value[4] = {q[0], v.x(), v.y(), v.z()};
        if (f > 0 && value[0] * prev[0] + value[1] * prev[1] + value[2] * prev[2] + value[3] * prev[3] < 0.0)
          for (double& c : value) c = -c;
        for (int c = 0; c < 4; ++c) o[c] = float(prev[c] = value[c]);
        continue;
      }
      const Eigen::Matrix3d m = Eigen::Quaterniond(q[0], v.x(), v.y(), v.z()).toRotationMatrix();
      double raw[3];
      MatrixToEuler(m, axes[size_t(j)], raw);
      double* last = previous_raw.data() + 3 * size_t(j);
      double* turns = unwrap.data() + 3 * size_t(j);
      for (int c = 0; c < 3; ++c) {
        if (f > 0) turns[c] += std::round((raw[c] - last[c]) / kTwoPi) * kTwoPi;
        last[c] = raw[c];
        o[c] = float(raw[c] - turns[c]);
      }
      o[3] = 0.0f;
    }
  }
  return true;
}

}  // namespace walktune
