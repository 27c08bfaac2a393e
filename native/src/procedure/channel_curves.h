#pragma once

#include <cstdint>

#include "walktune/procedure/params.h"
#include "walktune/procedure/timing_curve.h"

namespace walktune::procedure_internal {

// Where a phase falls among the keys: its interval, the interval's timing basis, and the whole cycles
// before it. Independent of the parameters, so a frame computes it once for all channels.
struct PhasePoint {
  int interval;
  double cycle;
  TimingBasis basis;
};
PhasePoint AtPhase(double phase);

// The 21 channel curves of one parameter set, ready to sample: key values, monotone tangents and
// eases. Built once per parameter vector so that sampling a frame is a handful of multiplications.
struct ChannelCurves {
  // keys[c][0..3] are K0..K3; keys[c][4] closes the cycle (K0, plus 1 for the foot progress, which
  // accumulates a stride per cycle).
  double keys[kChannelCount][kKeyCount + 1];
  // Slopes at the keys in value per unit phase (Fritsch-Butland: zero at extrema and next to flat
  // intervals, so a curve never leaves the range of its two keys).
  double tangents[kChannelCount][kKeyCount + 1];
  double ease[kChannelCount][kIntervalCount][2];  // [ease_out, ease_in] of each interval.

  // Builds the channels of the mask `channels` (bit c = channel c); the others are left unset.
  void Build(const double* params, uint32_t channels = (1u << kChannelCount) - 1);
  // The left-side curve of a channel at any phase.
  double Left(int channel, double phase) const;
  double Left(int channel, const PhasePoint& at) const;
  // What a joint uses: sided channels sample the left curve at the side's own phase; centre channels
  // combine the left curve with the right half's mirror half a cycle later.
  double Value(int channel, double phase) const;
  // The same at `at` (the phase) and `mirror` (the phase plus half a cycle).
  double Value(int channel, const PhasePoint& at, const PhasePoint& mirror) const;
};

// Centre channels that change sign under the left-right mirror (lateral shift, yaw, roll).
bool ChannelIsOdd(int channel);

constexpr double kKeySpacing = 1.0 / kKeyCount;

inline double Hermite(double p0, double p1, double m0, double m1, double s) {
  const double s2 = s * s, s3 = s2 * s;
  return (2.0 * s3 - 3.0 * s2 + 1.0) * p0 + (s3 - 2.0 * s2 + s) * m0 + (-2.0 * s3 + 3.0 * s2) * p1 +
         (s3 - s2) * m1;
}

// Inline: the pose job samples about forty of these per frame.
inline double ChannelCurves::Left(int c, const PhasePoint& at) const {
  const int i = at.interval;
  const double s = TimingCurve(at.basis, ease[c][i][0], ease[c][i][1]);
  const double v = Hermite(keys[c][i], keys[c][i + 1], tangents[c][i] * kKeySpacing,
                           tangents[c][i + 1] * kKeySpacing, s);
  return c == kChFootProgress ? v + at.cycle : v;
}

inline double ChannelCurves::Value(int c, const PhasePoint& at, const PhasePoint& mirror) const {
  if (ChannelIsSided(c)) return Left(c, at);
  const double mirrored = Left(c, mirror);
  return 0.5 * (Left(c, at) + (ChannelIsOdd(c) ? -mirrored : mirrored));
}

}  // namespace walktune::procedure_internal
