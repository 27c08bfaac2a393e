#pragma once

#include "walktune/procedure/params.h"

namespace walktune::procedure_internal {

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

  void Build(const double* params);
  // The left-side curve of a channel at any phase.
  double Left(int channel, double phase) const;
  // What a joint uses: sided channels sample the left curve at the side's own phase; centre channels
  // combine the left curve with the right half's mirror half a cycle later.
  double Value(int channel, double phase) const;
};

// Centre channels that change sign under the left-right mirror (lateral shift, yaw, roll).
bool ChannelIsOdd(int channel);

}  // namespace walktune::procedure_internal
