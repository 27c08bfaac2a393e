#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "walktune/procedure/params.h"
#include "walktune/procedure/timing_curve.h"
#include "walktune/procedure/walk_procedure.h"

namespace walktune {
namespace {

TEST(TimingCurve, EndsAtZeroAndOneAndDefaultIsIdentity) {
  for (double eo : {-1.0, -0.3, 0.0, 0.5, 1.0})
    for (double ei : {-1.0, 0.0, 0.7, 1.0}) {
      EXPECT_NEAR(TimingCurve(0.0, eo, ei), 0.0, 1e-15);
      EXPECT_NEAR(TimingCurve(1.0, eo, ei), 1.0, 1e-15);
      EXPECT_NEAR(TimingCurveSlope(0.0, eo, ei), 1.0 - eo, 1e-12);
      EXPECT_NEAR(TimingCurveSlope(1.0, eo, ei), 1.0 - ei, 1e-12);
    }
  for (double u = 0.0; u <= 1.0; u += 0.01) EXPECT_NEAR(TimingCurve(u, 0.0, 0.0), u, 1e-15);
}

TEST(TimingCurve, MonotoneForEveryEaseInBounds) {
  const int n = 41;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      const double eo = kEaseMin + (kEaseMax - kEaseMin) * a / (n - 1);
      const double ei = kEaseMin + (kEaseMax - kEaseMin) * b / (n - 1);
      double prev = 0.0;
      for (int k = 1; k <= 400; ++k) {
        const double u = k / 400.0;
        const double s = TimingCurve(u, eo, ei);
        ASSERT_GE(s, prev - 1e-15) << "eo=" << eo << " ei=" << ei << " u=" << u;
        ASSERT_GE(TimingCurveSlope(u, eo, ei), -1e-12);
        prev = s;
      }
    }
}

// Every channel curve stays between its two keys on every interval (no overshoot), for random
// parameter sets in bounds, so e.g. a planted foot never dips and the swing apex is the key.
TEST(ChannelCurves, StayBetweenTheirKeysForRandomParameters) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> p(kParamCount);
    for (int i = 0; i < kParamCount; ++i) {
      const ParamSpec& s = Param(i);
      p[size_t(i)] = std::uniform_real_distribution<double>(s.lower, s.upper)(rng);
      if (trial % 4 == 0 && s.kind == ParamKind::kTiming) p[size_t(i)] = (i % 2) ? s.lower : s.upper;
    }
    for (int c = 0; c < kChannelCount; ++c) {
      double keys[kKeyCount];
      ChannelKeys(p.data(), c, keys);
      for (int i = 0; i < kIntervalCount; ++i) {
        const double a = keys[i];
        const double b = i + 1 < kKeyCount ? keys[i + 1] : keys[0] + (c == kChFootProgress ? 1.0 : 0.0);
        EXPECT_NEAR(ChannelCurve(p.data(), c, 0.25 * i), a, 1e-12) << ChannelName(c);
        double prev = a;
        for (int k = 1; k <= 50; ++k) {
          const double v = ChannelCurve(p.data(), c, 0.25 * (i + k / 50.0) - (k == 50 ? 1e-13 : 0.0));
          ASSERT_GE(v, std::min(a, b) - 1e-9) << ChannelName(c) << " interval " << i;
          ASSERT_LE(v, std::max(a, b) + 1e-9) << ChannelName(c) << " interval " << i;
          // Monotone in time: never turns back between two keys.
          if (b >= a) ASSERT_GE(v, prev - 1e-9) << ChannelName(c);
          else ASSERT_LE(v, prev + 1e-9) << ChannelName(c);
          prev = v;
        }
      }
    }
  }
}

TEST(ChannelCurves, FootProgressAdvancesOneStridePerCycle) {
  const std::vector<double> p = DefaultParams();
  for (double t : {0.0, 0.3, 0.6, 0.9})
    EXPECT_NEAR(ChannelCurve(p.data(), kChFootProgress, t + 2.0) - ChannelCurve(p.data(), kChFootProgress, t), 2.0,
                1e-12);
  EXPECT_NEAR(ChannelCurve(p.data(), kChFootLift, 0.75), p[kStepHeight], 1e-15);
}

}  // namespace
}  // namespace walktune
