#include "channel_curves.h"

#include <cmath>

#include "walktune/procedure/timing_curve.h"
#include "walktune/procedure/walk_procedure.h"

namespace walktune {
namespace procedure_internal {
namespace {

// Fritsch-Butland slope from the two neighbouring secants: their harmonic mean when they agree in
// sign, else zero. It is at most twice the smaller secant, which keeps each Hermite piece monotone.
double MonotoneSlope(double d0, double d1) {
  if (d0 * d1 <= 0.0) return 0.0;
  return 2.0 * d0 * d1 / (d0 + d1);
}

}  // namespace

bool ChannelIsOdd(int channel) {
  switch (channel) {
    case kChPelvisSway:
    case kChPelvisYaw:
    case kChPelvisRoll:
    case kChSpineTwist:
    case kChSpineSideBend:
    case kChHeadYaw: return true;
    default: return false;
  }
}

void ChannelCurves::Build(const double* params, uint32_t channels) {
  for (int c = 0; c < kChannelCount; ++c) {
    if (!(channels & (1u << c))) continue;
    ChannelKeys(params, c, keys[c]);
    const double period_step = c == kChFootProgress ? 1.0 : 0.0;
    keys[c][kKeyCount] = keys[c][0] + period_step;
    // Unwrapped neighbours K-1 and K5 so every key sees two secants.
    const double before = keys[c][kKeyCount - 1] - period_step;
    const double after = keys[c][1] + period_step;
    double secant[kKeyCount + 2];
    secant[0] = (keys[c][0] - before) / kKeySpacing;
    for (int k = 0; k < kKeyCount; ++k) secant[k + 1] = (keys[c][k + 1] - keys[c][k]) / kKeySpacing;
    secant[kKeyCount + 1] = (after - keys[c][kKeyCount]) / kKeySpacing;
    for (int k = 0; k <= kKeyCount; ++k) tangents[c][k] = MonotoneSlope(secant[k], secant[k + 1]);
    for (int i = 0; i < kIntervalCount; ++i) {
      ease[c][i][0] = params[TimingParamIndex(c, i, false)];
      ease[c][i][1] = params[TimingParamIndex(c, i, true)];
    }
  }
}

PhasePoint AtPhase(double phase) {
  const double cycle = std::floor(phase);
  const double t = (phase - cycle) * kKeyCount;
  int i = int(t);
  if (i >= kIntervalCount) i = kIntervalCount - 1;
  return {i, cycle, TimingBasisAt(t - i)};
}

double ChannelCurves::Left(int c, double phase) const { return Left(c, AtPhase(phase)); }

double ChannelCurves::Value(int c, double phase) const {
  if (ChannelIsSided(c)) return Left(c, phase);
  return Value(c, AtPhase(phase), AtPhase(phase + 0.5));
}

}  // namespace procedure_internal

void ChannelKeys(const double* p, int channel, double out[kKeyCount]) {
  auto set = [&](double a, double b, double c, double d) {
    out[0] = a;
    out[1] = b;
    out[2] = c;
    out[3] = d;
  };
  // Half the pelvis tilt oscillation is taken out by the spine and half by the neck, so the gaze stays
  // level without either joint doing all of it.
  const double half_tilt = 0.5 * p[kPelvisTilt];
  // A hanging arm keeps its world direction while the chest rolls: it abducts by minus the chest roll
  // (pelvis roll plus side bend, which bends the other way).
  const double chest_roll = p[kPelvisRoll] - p[kSpineSideBend];
  switch (channel) {
    case kChFootProgress: set(0, 0, 0, p[kSwingPassing]); break;
    case kChFootLift: set(0, 0, 0, p[kStepHeight]); break;
    case kChFootLateral: set(0, 0, 0, p[kSwingLateral]); break;
    case kChFootPitch: set(p[kHeelStrikePitch], 0, p[kPushOffPitch], p[kSwingFootPitch]); break;
    case kChToePitch: set(0, 0, p[kPushOffToeBend], 0); break;
    case kChPelvisSurge: set(p[kPelvisSurge], -p[kPelvisSurge], p[kPelvisSurge], -p[kPelvisSurge]); break;
    case kChPelvisHeight: {
      const double low = -p[kPelvisDrop], high = -p[kPelvisDrop] + p[kPelvisBob];
      set(low, high, low, high);
      break;
    }
    case kChPelvisSway: set(0, p[kPelvisSway], 0, -p[kPelvisSway]); break;
    case kChPelvisYaw: set(p[kPelvisYaw], 0, -p[kPelvisYaw], 0); break;
    case kChPelvisRoll: set(0, p[kPelvisRoll], 0, -p[kPelvisRoll]); break;
    case kChPelvisTilt: set(p[kPelvisTilt], -p[kPelvisTilt], p[kPelvisTilt], -p[kPelvisTilt]); break;
    case kChSpinePitch: {
      const double a = p[kSpineLean] - half_tilt, b = p[kSpineLean] + half_tilt;
      set(a, b, a, b);
      break;
    }
    case kChSpineTwist: set(-p[kSpineTwist], 0, p[kSpineTwist], 0); break;
    case kChSpineSideBend: set(0, p[kSpineSideBend], 0, -p[kSpineSideBend]); break;
    case kChHeadPitch: {
      const double a = p[kHeadPitch] - half_tilt, b = p[kHeadPitch] + half_tilt;
      set(a, b, a, b);
      break;
    }
    // The head keeps facing the walking direction: it turns back by the chest's yaw (pelvis yaw plus
    // spine twist, which turns the other way). Fits of the 22 CMU clips gained nothing from a free head
    // yaw amplitude, and a head that swings with the shoulders looks wrong.
    case kChHeadYaw: {
      const double facing = p[kSpineTwist] - p[kPelvisYaw];
      set(facing, 0, -facing, 0);
      break;
    }
    case kChShoulderSwing:
      set(p[kArmForward] - p[kArmSwing], p[kArmForward], p[kArmForward] + p[kArmSwing], p[kArmForward]);
      break;
    case kChShoulderAbduction:
      set(p[kArmAbduction], p[kArmAbduction] - chest_roll, p[kArmAbduction], p[kArmAbduction] + chest_roll);
      break;
    case kChElbowFlex: {
      const double f = p[kElbowFlex], e = p[kElbowSwing];
      set(f, f + 0.5 * e, f + e, f + 0.5 * e);
      break;
    }
    // The scapula follows the humerus at about a quarter of its angle for small swings.
    case kChClavicleSwing: set(-0.25 * p[kArmSwing], 0, 0.25 * p[kArmSwing], 0); break;
    case kChWristFlex: set(0, 0.25 * p[kElbowSwing], 0.5 * p[kElbowSwing], 0.25 * p[kElbowSwing]); break;
    default: set(0, 0, 0, 0); break;
  }
}

double ChannelCurve(const double* params, int channel, double phase) {
  procedure_internal::ChannelCurves curves;
  curves.Build(params);
  return curves.Left(channel, phase);
}

}  // namespace walktune
