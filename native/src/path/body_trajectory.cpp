#include "walktune/path/body_trajectory.h"

#include <algorithm>
#include <cmath>

namespace walktune {
namespace {

// Arc samples per radian of a rounded corner (one every 2 degrees): footprints and the body are
// interpolated along the chords, within 0.02% of the radius of the true arc.
constexpr double kSamplesPerRadian = 90.0 / M_PI;

// What a right-angle corner's rounding cuts off its vertex, in wanted radii (sqrt(2) - 1). A sharper
// corner gets a tighter arc that cuts no more, so the walk does not leave a hairpin path far before
// its tip; one tighter than the spin radius is turned on the spot.
const double kMaxCutRadii = std::sqrt(2.0) - 1.0;

}  // namespace

BodyTrajectory BodyTrajectory::Round(const PathPolyline& path, const std::function<double(double)>& step_length_at,
                                     double max_turn_rad, double spin_radius_m) {
  const std::vector<Eigen::Vector3d>& P = path.points();
  const size_t n = P.size();
  // Arc length at each point, summed as PathPolyline does, so a path without corners maps to itself.
  std::vector<double> arc(n, 0.0), heading(n - 1, 0.0);
  for (size_t i = 1; i < n; ++i) arc[i] = arc[i - 1] + (P[i] - P[i - 1]).head<2>().norm();
  for (size_t i = 0; i + 1 < n; ++i) heading[i] = HeadingOf((P[i + 1] - P[i]).head<2>());

  // Per vertex: the turn, the wanted radius and the tangent length that radius needs.
  std::vector<double> turn(n, 0.0), wanted(n, 0.0), want_t(n, 0.0);
  for (size_t i = 1; i + 1 < n; ++i) {
    turn[i] = AngleDifference(heading[i], heading[i - 1]);
    if (std::abs(turn[i]) < 1e-9) {
      turn[i] = 0.0;
      continue;
    }
    wanted[i] = step_length_at(arc[i]) / max_turn_rad;
    want_t[i] = wanted[i] * std::tan(0.5 * std::abs(turn[i]));
  }
  // Room on piece j (from point j to j + 1) for the corner at its vertex `v`: an end piece keeps a
  // millimetre straight (the trajectory continues straight beyond the path's ends), an inner one is
  // shared between its two corners in proportion to what they want.
  auto room = [&](size_t j, size_t v) {
    const double len = arc[j + 1] - arc[j];
    const bool first = j == 0, last = j + 2 == n;
    if (first || last) return std::max(0.0, len - 1e-3);
    const double both = want_t[j] + want_t[j + 1];
    return both <= len ? want_t[v] : len * want_t[v] / both;
  };

  BodyTrajectory out;
  // Two corners sharing all of a piece between them meet in one point: it is kept once.
  auto add = [&](const Knot& k) {
    if (out.knots_.empty() || k.d > out.knots_.back().d + 1e-12) out.knots_.push_back(k);
  };
  auto knot = [&](double d, const Eigen::Vector2d& xy, double h, double s) {
    add({d, Eigen::Vector3d(xy.x(), xy.y(), path.At(s).position.z()), h, s});
  };
  // On straight stretches the walking distance is the path's arc length plus `shift`, which each
  // corner changes by its walking distance less the path it replaces.
  double shift = 0.0, h = heading[0];
  add({0.0, P[0], h, 0.0});
  for (size_t i = 1; i + 1 < n; ++i) {
    if (turn[i] == 0.0) {
      add({arc[i] + shift, P[i], h, arc[i]});
      continue;
    }
    const double half = 0.5 * std::abs(turn[i]);
    const double tan_half = std::tan(half);
    double t = std::min({want_t[i], room(i - 1, i), room(i, i)});
    double radius = std::min(wanted[i], t / tan_half);
    const double cut = 1.0 / std::cos(half) - 1.0;
    if (cut > 0.0) radius = std::min(radius, kMaxCutRadii * wanted[i] / cut);
    if (!(radius >= spin_radius_m)) radius = 0.0;  // Also catches a turn of pi (cut infinite).
    t = radius * tan_half;
    if (!std::isfinite(t)) t = 0.0;

    Corner c;
    c.path_arc_m = arc[i];
    c.turn_rad = turn[i];
    c.radius_m = radius;
    c.wanted_radius_m = wanted[i];
    c.tangent_m = t;
    const Eigen::Vector2d dir_in = DirectionOf(heading[i - 1]);
    const Eigen::Vector2d t0 = P[i].head<2>() - t * dir_in;
    const double d = arc[i] - t + shift;
    c.start_m = d;
    const double sign = turn[i] > 0.0 ? 1.0 : -1.0;
    const Eigen::Vector2d centre = t0 + radius * sign * LeftOf(heading[i - 1]);
    const int samples = std::max(1, int(std::ceil(std::abs(turn[i]) * kSamplesPerRadian)));
    for (int k = 0; k <= samples; ++k) {
      const double u = double(k) / samples;
      const double phi = turn[i] * u;
      const Eigen::Vector2d xy = radius > 0.0 ? Eigen::Vector2d(centre - radius * sign * LeftOf(heading[i - 1] + phi))
                                              : Eigen::Vector2d(P[i].head<2>());
      // Walking distance of the wanted radius: a step through the corner turns by at most the limit.
      knot(d + std::abs(phi) * wanted[i], xy, h + phi, arc[i] - t + 2.0 * t * u);
    }
    c.end_m = d + std::abs(turn[i]) * wanted[i];
    shift = c.end_m - (arc[i] + t);
    h += turn[i];
    out.corners_.push_back(c);
  }
  add({arc[n - 1] + shift, P[n - 1], h, arc[n - 1]});
  return out;
}

BodyTrajectory::Sample BodyTrajectory::At(double d) const {
  // Piece i runs from knot i to i + 1; beyond either end the end piece (always straight) is extended.
  const size_t n = knots_.size();
  size_t i = 0;
  if (d >= knots_.back().d) {
    i = n - 2;
  } else if (d > 0.0) {
    i = size_t(std::upper_bound(knots_.begin(), knots_.end(), d, [](double v, const Knot& k) { return v < k.d; }) -
               knots_.begin()) - 1;
    i = std::min(i, n - 2);
  }
  const Knot& a = knots_[i];
  const Knot& b = knots_[i + 1];
  const double u = (d - a.d) / (b.d - a.d);
  Sample s;
  s.position = a.position + u * (b.position - a.position);
  // A straight piece keeps its heading exactly (not even the sign of a zero changes).
  s.heading_rad = d <= knots_.front().d || a.heading == b.heading ? a.heading
                  : d >= knots_.back().d                          ? b.heading
                                                                  : a.heading + u * (b.heading - a.heading);
  s.path_arc_m = a.path_arc + u * (b.path_arc - a.path_arc);
  return s;
}

double BodyTrajectory::Heading(double d, double half_window) const {
  if (!(half_window > 0.0)) return At(d).heading_rad;
  const double a = d - half_window, b = d + half_window;
  // Knots strictly inside the window.
  auto first = std::upper_bound(knots_.begin(), knots_.end(), a, [](double v, const Knot& k) { return v < k.d; });
  auto last = std::lower_bound(first, knots_.end(), b, [](const Knot& k, double v) { return k.d < v; });
  const double ha = At(a).heading_rad, hb = At(b).heading_rad;
  // Constant over the window (a straight stretch): exactly that heading.
  bool constant = ha == hb;
  for (auto k = first; constant && k != last; ++k) constant = k->heading == ha;
  if (constant) return ha;
  // The heading is piecewise linear in d: integrate it exactly over the window.
  double sum = 0.0, x = a, hx = ha;
  for (auto k = first; k != last; ++k) {
    sum += 0.5 * (hx + k->heading) * (k->d - x);
    x = k->d;
    hx = k->heading;
  }
  sum += 0.5 * (hx + hb) * (b - x);
  return sum / (b - a);
}

double BodyTrajectory::Covered(double d) const {
  double covered = d;
  for (const Corner& c : corners_) {
    const double extra = std::abs(c.turn_rad) * (c.wanted_radius_m - c.radius_m);
    if (d >= c.end_m) {
      covered -= extra;
    } else if (d > c.start_m) {
      covered -= extra * (d - c.start_m) / (c.end_m - c.start_m);
    }
  }
  return covered;
}

double BodyTrajectory::DistanceOfPathArc(double s) const {
  // Straight stretches keep the path's lengths; a corner maps its 2 * tangent of path onto its arc.
  double shift = 0.0;
  for (const Corner& c : corners_) {
    const double from = c.path_arc_m - c.tangent_m, to = c.path_arc_m + c.tangent_m;
    if (s <= from) break;
    if (s < to) return c.start_m + (s - from) / (to - from) * (c.end_m - c.start_m);
    shift = c.end_m - to;
  }
  return s + shift;
}

}  // namespace walktune
