#include "walktune/procedure/timing_curve.h"

namespace walktune {

double TimingCurve(double u, double ease_out, double ease_in) {
  // Cubic Hermite from (0, 0) to (1, 1).
  return TimingCurve(TimingBasisAt(u), ease_out, ease_in);
}

double TimingCurveSlope(double u, double ease_out, double ease_in) {
  const double m0 = 1.0 - ease_out, m1 = 1.0 - ease_in;
  const double u2 = u * u;
  return (-6.0 * u2 + 6.0 * u) + m0 * (3.0 * u2 - 4.0 * u + 1.0) + m1 * (3.0 * u2 - 2.0 * u);
}

}  // namespace walktune
