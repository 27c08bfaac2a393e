#include "walktune/path/path_polyline.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "walktune/error.h"

namespace walktune {

double HeadingOf(const Eigen::Vector2d& d) { return std::atan2(-d.x(), d.y()); }
Eigen::Vector2d DirectionOf(double h) { return Eigen::Vector2d(-std::sin(h), std::cos(h)); }
Eigen::Vector2d LeftOf(double h) { return Eigen::Vector2d(-std::cos(h), -std::sin(h)); }

double AngleDifference(double a, double b) {
  double d = std::fmod(a - b, 2.0 * M_PI);
  if (d <= -M_PI) d += 2.0 * M_PI;
  if (d > M_PI) d -= 2.0 * M_PI;
  return d;
}

PathPolyline PathPolyline::Build(const std::vector<Eigen::Vector3d>& points, const std::string& source) {
  PathPolyline path;
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite())
      throw Error(source + ": points[" + std::to_string(i) + "] is not a finite [x, y, z] in metres");
    if (!path.points_.empty() && (points[i] - path.points_.back()).head<2>().norm() < 1e-6) continue;
    path.points_.push_back(points[i]);
  }
  if (path.points_.size() < 2)
    throw Error(source + ": a path needs at least two points apart in the ground plane (got " +
                std::to_string(points.size()) + " points)");
  path.arc_.assign(path.points_.size(), 0.0);
  for (size_t i = 1; i < path.points_.size(); ++i)
    path.arc_[i] = path.arc_[i - 1] + (path.points_[i] - path.points_[i - 1]).head<2>().norm();
  if (path.length() < 0.01)
    throw Error(source + ": the path is only " + std::to_string(path.length()) + " m long in the ground plane");
  return path;
}

PathPolyline::Sample PathPolyline::At(double s) const {
  // Piece i runs from point i to i + 1; beyond the ends the first or last piece is extended.
  size_t i = 0;
  if (s >= arc_.back()) {
    i = points_.size() - 2;
  } else if (s > 0.0) {
    i = size_t(std::upper_bound(arc_.begin(), arc_.end(), s) - arc_.begin()) - 1;
    i = std::min(i, points_.size() - 2);
  }
  const Eigen::Vector3d& a = points_[i];
  const Eigen::Vector3d& b = points_[i + 1];
  const double len = arc_[i + 1] - arc_[i];
  const double u = (s - arc_[i]) / len;
  Sample out;
  out.position = a + u * (b - a);
  out.heading_rad = HeadingOf((b - a).head<2>());
  return out;
}

double PathPolyline::Project(const Eigen::Vector2d& p) const {
  double best_s = 0.0, best_d2 = std::numeric_limits<double>::infinity();
  const size_t pieces = points_.size() - 1;
  for (size_t i = 0; i < pieces; ++i) {
    const Eigen::Vector2d a = points_[i].head<2>(), b = points_[i + 1].head<2>();
    const double len = arc_[i + 1] - arc_[i];
    double u = (p - a).dot(b - a) / (len * len);
    // Only the end pieces extend past their outer point.
    const double lo = i == 0 ? -std::numeric_limits<double>::infinity() : 0.0;
    const double hi = i + 1 == pieces ? std::numeric_limits<double>::infinity() : 1.0;
    u = std::clamp(u, lo, hi);
    const double d2 = (a + u * (b - a) - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_s = arc_[i] + u * len;
    }
  }
  return best_s;
}

}  // namespace walktune
