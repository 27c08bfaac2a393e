#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

// A walking path: a polyline in metres, Z up, parametrised by its horizontal arc length. Heights are
// carried along (a path may climb) but distances and headings are measured in the ground plane, which
// is what footsteps are laid out in.
namespace walktune {

// Heading convention of the whole path module: a rotation about +Z from the +Y axis, so heading 0
// walks along +Y (the procedure's direction) and pi/2 along -X.
double HeadingOf(const Eigen::Vector2d& direction);
Eigen::Vector2d DirectionOf(double heading_rad);
// The character's left for a heading (the procedure puts the left foot at -X when walking along +Y).
Eigen::Vector2d LeftOf(double heading_rad);
// a - b wrapped into (-pi, pi].
double AngleDifference(double a, double b);

class PathPolyline {
 public:
  struct Sample {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    double heading_rad = 0.0;  // Tangent heading of the polyline piece at that arc length.
  };

  // Validates and builds: at least two points, all finite; consecutive points closer than 1e-6 m in
  // the ground plane are merged; a path shorter than 1 cm is refused. `source` names the input in
  // errors (walktune::Error).
  static PathPolyline Build(const std::vector<Eigen::Vector3d>& points, const std::string& source = "path");

  double length() const { return arc_.empty() ? 0.0 : arc_.back(); }
  const std::vector<Eigen::Vector3d>& points() const { return points_; }

  // Point and tangent at arc length s. Beyond either end the path continues straight along its end
  // piece, so a footstep or a body position just before the start or after the end is defined.
  Sample At(double s) const;
  // Arc length of the point of the path nearest to `p` in the ground plane (the path extended at both
  // ends, so a point before the start gets a negative arc length).
  double Project(const Eigen::Vector2d& p) const;

 private:
  std::vector<Eigen::Vector3d> points_;
  std::vector<double> arc_;  // Cumulative horizontal arc length at each point.
};

}  // namespace walktune
