#include <cmath>
#include <sstream>
#include <string>
#include <unordered_map>

#include "walktune/error.h"
#include "walktune/procedure/params.h"
#include "walktune/procedure/timing_curve.h"

namespace walktune {
namespace {

constexpr const char* kChannelNames[kChannelCount] = {
    "foot_progress", "foot_lift",    "foot_lateral",    "foot_pitch",       "toe_pitch",
    "pelvis_surge",  "pelvis_height", "pelvis_sway",    "pelvis_yaw",       "pelvis_roll",
    "pelvis_tilt",   "spine_pitch",  "spine_twist",     "spine_side_bend",  "head_pitch",
    "head_yaw",      "shoulder_swing", "shoulder_abduction", "elbow_flex",  "clavicle_swing",
    "wrist_flex",
};

constexpr bool kChannelSided[kChannelCount] = {
    true,  true,  true,  true,  true,   // Feet.
    false, false, false, false, false, false,  // Pelvis.
    false, false, false, false, false,  // Spine and head.
    true,  true,  true,  true,  true,   // Arms.
};

constexpr const char* kKeyNames[kKeyCount] = {"left_contact", "right_passing", "right_contact",
                                              "left_passing"};

// Keyframe rows. Bounds are what a human walk can do (a lunge-deep pelvis drop, a high step over an
// obstacle, an arm swing to 60 degrees); defaults are a relaxed adult walk of about 1.3 m/s.
struct KeyRow {
  const char* name;
  ParamUnit unit;
  double lower, upper, default_value;
  const char* description;
};

constexpr KeyRow kKeyRows[kKeyParamCount] = {
    {"step_length", ParamUnit::kLegLength, 0.25, 1.45, 0.80,
     "Distance between successive opposite-foot contacts along the walking direction."},
    {"step_height", ParamUnit::kLegLength, 0.02, 0.50, 0.12,
     "Swing ankle lift at passing above the ankle's planted height (the swing apex)."},
    {"step_width", ParamUnit::kLegLength, 0.0, 0.40, 0.15,
     "Lateral distance between the left and right footprints (ankle centres)."},
    {"swing_passing", ParamUnit::kFraction, 0.2, 0.8, 0.5,
     "Fraction of the stride the swing foot has covered when it passes the stance foot."},
    {"swing_lateral", ParamUnit::kLegLength, -0.05, 0.15, 0.01,
     "Outward swing of the ankle at passing (circumduction)."},
    {"heel_strike_pitch", ParamUnit::kDegrees, -10.0, 35.0, 12.0,
     "Foot pitch at its own contact, toes up positive."},
    {"push_off_pitch", ParamUnit::kDegrees, -45.0, 15.0, -5.0,
     "Foot pitch at the other foot's contact (late stance), toes up positive."},
    {"swing_foot_pitch", ParamUnit::kDegrees, -60.0, 30.0, 5.0,
     "Foot pitch at passing, toes up positive."},
    {"push_off_toe_bend", ParamUnit::kDegrees, -10.0, 50.0, 10.0,
     "Toe bend relative to the foot at the other foot's contact, toes up positive."},
    {"pelvis_drop", ParamUnit::kLegLength, -0.05, 0.30, 0.10,
     "How far the pelvis is below its rest height at contact."},
    {"pelvis_bob", ParamUnit::kLegLength, 0.0, 0.12, 0.02,
     "Pelvis rise from contact to passing."},
    {"pelvis_surge", ParamUnit::kLegLength, -0.06, 0.06, 0.01,
     "Pelvis ahead of steady progression at contact and behind it at passing."},
    {"pelvis_lead", ParamUnit::kLegLength, -0.10, 0.15, 0.01,
     "Pelvis ahead of the stance ankle at mid-stance: the trunk carried forward over the feet."},
    {"pelvis_sway", ParamUnit::kLegLength, -0.02, 0.10, 0.025,
     "Lateral pelvis shift toward the stance foot at passing."},
    {"pelvis_yaw", ParamUnit::kDegrees, -8.0, 20.0, 5.0,
     "Pelvis rotation about the vertical that brings the leading hip forward at contact."},
    {"pelvis_roll", ParamUnit::kDegrees, -8.0, 12.0, 3.0,
     "Pelvis drop on the swing side at passing (hip obliquity)."},
    {"pelvis_tilt", ParamUnit::kDegrees, -8.0, 8.0, 1.5,
     "Forward pelvis tilt at contact, backward at passing; trunk and neck share its compensation."},
    {"spine_lean", ParamUnit::kDegrees, -10.0, 25.0, 3.0,
     "Mean forward lean of the chest relative to the pelvis."},
    {"spine_twist", ParamUnit::kDegrees, -10.0, 25.0, 8.0,
     "Chest counter-rotation against the pelvis at contact (opposite shoulder forward)."},
    {"spine_side_bend", ParamUnit::kDegrees, -10.0, 10.0, 1.5,
     "Chest bend toward the stance side at passing."},
    {"head_pitch", ParamUnit::kDegrees, -45.0, 25.0, 0.0,
     "Mean head pitch relative to the chest, nose down positive."},
    {"arm_swing", ParamUnit::kDegrees, 0.0, 60.0, 18.0,
     "Arm swing amplitude about the shoulder; each arm swings opposite to its leg."},
    {"arm_forward", ParamUnit::kDegrees, -20.0, 30.0, 5.0,
     "Mean forward angle of the swinging upper arm from hanging straight down."},
    {"arm_abduction", ParamUnit::kDegrees, -5.0, 40.0, 8.0,
     "Upper arm held out sideways from the trunk."},
    {"elbow_flex", ParamUnit::kDegrees, 0.0, 100.0, 15.0,
     "Elbow bend with the arm at its backmost."},
    {"elbow_swing", ParamUnit::kDegrees, 0.0, 60.0, 15.0,
     "Extra elbow bend with the arm at its foremost (the wrist trails it by half)."},
};

std::vector<ParamSpec> BuildTable() {
  std::vector<ParamSpec> table;
  table.reserve(kParamCount);
  for (const KeyRow& r : kKeyRows)
    table.push_back({r.name, ParamKind::kKeyframe, r.unit, r.lower, r.upper, r.default_value,
                     r.description, -1, -1, false});
  // Names and descriptions of timing rows must outlive the table; keep them in static storage.
  static std::vector<std::string> names, descriptions;
  names.reserve(kTimingParamCount);
  descriptions.reserve(kTimingParamCount);
  for (int c = 0; c < kChannelCount; ++c) {
    for (int i = 0; i < kIntervalCount; ++i) {
      for (int in = 0; in < 2; ++in) {
        const char* key = kKeyNames[in ? (i + 1) % kKeyCount : i];
        names.push_back(std::string(kChannelNames[c]) + (in ? "_ease_in_" : "_ease_out_") + key);
        descriptions.push_back(std::string("Ease of ") + kChannelNames[c] +
                               (in ? " arriving at " : " leaving ") + key + " (interval " +
                               kKeyNames[i] + " to " + kKeyNames[(i + 1) % kKeyCount] +
                               "); 0 linear, 1 stops at the key, -2 three times the mean rate.");
        table.push_back({names.back().c_str(), ParamKind::kTiming, ParamUnit::kEase, kEaseMin, kEaseMax,
                         0.0, descriptions.back().c_str(), c, i, in == 1});
      }
    }
  }
  return table;
}

// Channels each keyframe parameter enters (see ChannelKeys in channel_curves.cpp).
uint32_t KeyParamChannels(int k) {
  auto bit = [](int c) { return 1u << c; };
  switch (k) {
    case kStepLength: return bit(kChFootProgress) | bit(kChPelvisSurge);
    case kStepHeight: return bit(kChFootLift);
    case kStepWidth: return bit(kChFootLateral);
    case kSwingPassing: return bit(kChFootProgress);
    case kSwingLateral: return bit(kChFootLateral);
    case kHeelStrikePitch:
    case kPushOffPitch:
    case kSwingFootPitch: return bit(kChFootPitch);
    case kPushOffToeBend: return bit(kChToePitch);
    case kPelvisDrop:
    case kPelvisBob: return bit(kChPelvisHeight);
    case kPelvisSurge: return bit(kChPelvisSurge);
    // A constant added to the pelvis progression where the surge channel is read.
    case kPelvisLead: return bit(kChPelvisSurge);
    case kPelvisSway: return bit(kChPelvisSway);
    case kPelvisYaw: return bit(kChPelvisYaw) | bit(kChHeadYaw);
    case kPelvisRoll: return bit(kChPelvisRoll) | bit(kChShoulderAbduction);
    case kPelvisTilt: return bit(kChPelvisTilt) | bit(kChSpinePitch) | bit(kChHeadPitch);
    case kSpineLean: return bit(kChSpinePitch);
    case kSpineTwist: return bit(kChSpineTwist) | bit(kChHeadYaw);
    case kSpineSideBend: return bit(kChSpineSideBend) | bit(kChShoulderAbduction);
    case kHeadPitch: return bit(kChHeadPitch);
    case kArmSwing: return bit(kChShoulderSwing) | bit(kChClavicleSwing);
    case kArmForward: return bit(kChShoulderSwing);
    case kArmAbduction: return bit(kChShoulderAbduction);
    case kElbowFlex: return bit(kChElbowFlex);
    case kElbowSwing: return bit(kChElbowFlex) | bit(kChWristFlex);
    default: return 0;
  }
}

std::string FormatValue(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

}  // namespace

const std::vector<ParamSpec>& ParamTable() {
  static const std::vector<ParamSpec> table = BuildTable();
  return table;
}

const ParamSpec& Param(int index) {
  const auto& t = ParamTable();
  if (index < 0 || index >= int(t.size()))
    throw Error("parameter index " + std::to_string(index) + " is out of range 0.." +
                std::to_string(t.size() - 1));
  return t[size_t(index)];
}

int FindParam(const std::string& name) {
  static const std::unordered_map<std::string, int> by_name = [] {
    std::unordered_map<std::string, int> m;
    const auto& t = ParamTable();
    for (size_t i = 0; i < t.size(); ++i) m.emplace(t[i].name, int(i));
    return m;
  }();
  const auto it = by_name.find(name);
  return it == by_name.end() ? -1 : it->second;
}

std::vector<double> DefaultParams() {
  std::vector<double> v;
  v.reserve(kParamCount);
  for (const ParamSpec& p : ParamTable()) v.push_back(p.default_value);
  return v;
}

const char* ParamKindName(ParamKind kind) { return kind == ParamKind::kKeyframe ? "keyframe" : "timing"; }

const char* ParamUnitName(ParamUnit unit) {
  switch (unit) {
    case ParamUnit::kLegLength: return "leg_length";
    case ParamUnit::kDegrees: return "deg";
    case ParamUnit::kFraction: return "fraction";
    case ParamUnit::kEase: return "ease";
  }
  return "?";
}

const char* ChannelName(int channel) {
  return channel >= 0 && channel < kChannelCount ? kChannelNames[channel] : "?";
}

bool ChannelIsSided(int channel) { return channel >= 0 && channel < kChannelCount && kChannelSided[channel]; }

const char* KeyName(int key) { return key >= 0 && key < kKeyCount ? kKeyNames[key] : "?"; }

std::string CheckParams(const double* values, int count) {
  if (count != kParamCount)
    return "expected " + std::to_string(kParamCount) + " parameter values, got " + std::to_string(count);
  if (values == nullptr) return "no parameter values given";
  const auto& t = ParamTable();
  for (int i = 0; i < kParamCount; ++i) {
    const ParamSpec& p = t[size_t(i)];
    const double v = values[i];
    if (!std::isfinite(v)) return std::string("parameter '") + p.name + "' is not a finite number";
    if (v < p.lower || v > p.upper)
      return std::string("parameter '") + p.name + "' = " + FormatValue(v) + " is outside its bounds [" +
             FormatValue(p.lower) + ", " + FormatValue(p.upper) + "] (" + ParamUnitName(p.unit) + ")";
  }
  return "";
}

void ValidateParams(const double* values, int count, const std::string& context) {
  const std::string message = CheckParams(values, count);
  if (!message.empty()) throw Error(context, 0, message);
}

uint32_t ChannelGroups(int channel) {
  const uint32_t legs = kGroupLeftLeg | kGroupRightLeg;
  switch (channel) {
    case kChFootProgress:
    case kChFootLift:
    case kChFootLateral: return kGroupRoot | legs;  // The reach limit lowers the pelvis.
    case kChFootPitch: return kGroupRoot | legs;  // Heel off raises the ankle: the reach limit again.
    case kChToePitch: return legs;
    case kChPelvisSurge:
    case kChPelvisHeight:
    case kChPelvisSway:
    case kChPelvisYaw:
    case kChPelvisRoll:
    case kChPelvisTilt: return kGroupRoot | legs;
    case kChSpinePitch:
    case kChSpineTwist:
    case kChSpineSideBend:
    case kChHeadPitch:
    case kChHeadYaw: return kGroupTrunk;
    case kChShoulderSwing:
    case kChShoulderAbduction:
    case kChElbowFlex:
    case kChClavicleSwing:
    case kChWristFlex: return kGroupLeftArm | kGroupRightArm;
    default: return 0;
  }
}

ParamInfluence Influence(int index) {
  const ParamSpec& p = Param(index);
  ParamInfluence out;
  if (p.kind == ParamKind::kTiming) {
    out.channels = 1u << p.channel;
    // Left side (or the left half of a centre channel) in the interval itself, the mirrored half in
    // the interval half a cycle later.
    out.phase_intervals = (1u << p.interval) | (1u << ((p.interval + 2) % kIntervalCount));
  } else {
    out.channels = KeyParamChannels(index);
    out.phase_intervals = (1u << kIntervalCount) - 1;
  }
  for (int c = 0; c < kChannelCount; ++c)
    if (out.channels & (1u << c)) out.groups |= ChannelGroups(c);
  return out;
}

int FrameInterval(int frame, int frames_per_cycle) {
  const int k = ((frame % frames_per_cycle) + frames_per_cycle) % frames_per_cycle;
  // Phase k/K lies in [i/4, (i+1)/4) for i = floor(4k/K), computed in integers to avoid rounding.
  return (k * kIntervalCount) / frames_per_cycle;
}

void IntervalFrames(int interval, int frames_per_cycle, int* first, int* end) {
  // Smallest k with 4k >= i*K, i.e. ceil(i*K/4).
  auto start = [&](int i) { return (i * frames_per_cycle + kIntervalCount - 1) / kIntervalCount; };
  *first = start(interval);
  *end = start(interval + 1);
}

}  // namespace walktune
