#pragma once

namespace walktune {

// Timing curve of one interval between two keys: maps the interval's normalised time u in [0, 1] to
// normalised progress s in [0, 1]. It is the cubic Hermite with s(0) = 0, s(1) = 1 and end slopes
// s'(0) = 1 - ease_out, s'(1) = 1 - ease_in. Ease values lie in [-2, 1], so both slopes lie in [0, 3],
// the square inside which a cubic Hermite on a unit rise is monotone (Fritsch-Carlson). Ease 0 is the
// identity (s = u), which is what makes default timings free of velocity jumps; ease 1 stops at the key
// (slow in/out); ease -2 leaves or arrives at three times the mean rate. The range was [-1, 1] until
// fits of the CMU walks pressed a quarter of the timings against its ends; steeper slopes than 3 need a
// non-cubic curve and, measured, made the fitted walks jerkier than the MoCap they fit.
double TimingCurve(double u, double ease_out, double ease_in);

// The three Hermite basis values of TimingCurve at one u. A frame's u does not depend on the eases, so
// the pose job computes them once per frame and phase and every channel reuses them; TimingCurve of
// the basis gives the same bits as TimingCurve(u, ...).
struct TimingBasis {
  double h01, h10, h11;
};
inline TimingBasis TimingBasisAt(double u) {
  const double u2 = u * u, u3 = u2 * u;
  return {-2.0 * u3 + 3.0 * u2, u3 - 2.0 * u2 + u, u3 - u2};
}
// s = h01 + m0 * h10 + m1 * h11 with m = 1 - ease.
inline double TimingCurve(const TimingBasis& b, double ease_out, double ease_in) {
  return b.h01 + (1.0 - ease_out) * b.h10 + (1.0 - ease_in) * b.h11;
}
// ds/du, for tests and for velocity bookkeeping.
double TimingCurveSlope(double u, double ease_out, double ease_in);

constexpr double kEaseMin = -2.0;
constexpr double kEaseMax = 1.0;

}  // namespace walktune
