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
// ds/du, for tests and for velocity bookkeeping.
double TimingCurveSlope(double u, double ease_out, double ease_in);

constexpr double kEaseMin = -2.0;
constexpr double kEaseMax = 1.0;

}  // namespace walktune
