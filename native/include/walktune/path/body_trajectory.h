#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "walktune/path/path_polyline.h"

// The body's trajectory along a path (docs/walk.md, "Turning"): the path with its corners rounded so
// that a step turns the feet by at most a limit. The footstep planner lays the footprints along it and
// the walk carries the body along it; this is the one place the rounding is done.
namespace walktune {

class BodyTrajectory {
 public:
  // One rounded corner of the path.
  struct Corner {
    double path_arc_m = 0.0;       // Arc length of the path's vertex.
    double turn_rad = 0.0;         // Signed turn (positive: to the left).
    double radius_m = 0.0;         // Radius of the arc the body walks (0: a turn on the spot).
    double wanted_radius_m = 0.0;  // Radius at which a step of the corner's length turns by the limit.
    double tangent_m = 0.0;        // Path length on each side of the vertex replaced by the arc.
    double start_m = 0.0, end_m = 0.0;  // Walking distance where the corner begins and ends.
    // Tighter than a step needs: steps here are shorter than asked (turning steps).
    bool tight() const { return radius_m < wanted_radius_m * (1.0 - 1e-9); }
  };

  struct Sample {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  // Body's ground point (the path's height).
    double heading_rad = 0.0;  // Tangent heading, continuous (not wrapped) along the trajectory.
    double path_arc_m = 0.0;   // Arc length of the path this point stands for.
  };

  // Rounds every corner of `path`. `step_length_at(s)` is the step length (metres) walked around a
  // vertex at path arc length s; its corner gets the radius wanted = step / max_turn_rad where the
  // neighbouring pieces leave room (a piece is shared between its two corners in proportion to what
  // they want). A corner that gets less is walked on a tighter arc, and one that would get an arc
  // tighter than `spin_radius_m` (a hairpin, a path that doubles back) is turned on the spot at the
  // vertex. Through such corners the walking distance is that of the wanted radius, so steps laid out
  // by walking distance are shorter there and still turn by at most the limit. A path without corners
  // is its own trajectory, point for point.
  static BodyTrajectory Round(const PathPolyline& path, const std::function<double(double)>& step_length_at,
                              double max_turn_rad, double spin_radius_m);

  // Walking distance from the path's start to its end.
  double length() const { return knots_.empty() ? 0.0 : knots_.back().d; }
  const std::vector<Corner>& corners() const { return corners_; }

  // Point and tangent at walking distance d; beyond either end the trajectory continues straight.
  Sample At(double d) const;
  // Heading averaged over [d - half_window, d + half_window]: smooth where the tangent is not, and an
  // average of headings changes by no more over a step than the headings it averages.
  double Heading(double d, double half_window) const;
  // Ground the body covers from the start to walking distance d (shorter than d through tight corners).
  double Covered(double d) const;
  // Walking distance of the point standing for path arc length s (segment starts are given on the path).
  double DistanceOfPathArc(double s) const;

 private:
  struct Knot {
    double d = 0.0;  // Walking distance.
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    double heading = 0.0;
    double path_arc = 0.0;
  };
  std::vector<Knot> knots_;
  std::vector<Corner> corners_;
};

}  // namespace walktune
