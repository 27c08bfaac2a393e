#pragma once

#include <cstdint>
#include <string>
#include <vector>

// The 194 parameters of the four-keyframe walk: one table, in one place. Everything else (the Python
// table, docs/parameters.md, the parameter-set files) is generated from or checked against it.
//
// Layout of a parameter vector (size kParamCount):
//   [0, 26)    keyframe parameters, in the order of enum KeyParam;
//   [26, 194)  timing parameters, index TimingParamIndex(channel, interval, ease_in), i.e.
//              26 + (channel * 4 + interval) * 2 + (ease_in ? 1 : 0).
//
// Keys and intervals. One gait cycle (phase 0..1) has four keys: K0 = left contact (0), K1 = right
// passing (0.25), K2 = right contact (0.5), K3 = left passing (0.75). Interval i runs from key i to key
// i + 1 (interval 3 wraps from K3 to the next cycle's K0). Every channel is one curve over the cycle
// written from the left half of the body; the right half reads the same curve half a cycle later
// (mirrored), and centre joints (pelvis, spine, head) combine the left curve with the right's mirror.
// So the timing parameter of (channel c, interval i) changes the left-side joints of c in phase
// interval i, the right-side joints in interval (i + 2) % 4, and the centre joints of c in both.
namespace walktune {

constexpr int kKeyParamCount = 26;
constexpr int kChannelCount = 21;
constexpr int kKeyCount = 4;
constexpr int kIntervalCount = 4;
constexpr int kTimingParamCount = kIntervalCount * kChannelCount * 2;  // 168.
constexpr int kParamCount = kKeyParamCount + kTimingParamCount;       // 194.

enum class ParamKind { kKeyframe, kTiming };

// What a parameter's value means. kLegLength values are multiples of the skeleton's rest leg length
// (hip-knee + knee-ankle, walktune::LegLength) so that one parameter set fits every character.
enum class ParamUnit { kLegLength, kDegrees, kFraction, kEase };

// Keyframe parameters, in table order. kStepLength and kStepHeight are the paper's a1 and a2, the
// coordinates of the gait library.
enum KeyParam : int {
  kStepLength = 0,      // Distance between successive opposite-foot contacts (leg lengths).
  kStepHeight,          // Ankle lift at the swing apex above its planted height (leg lengths).
  kStepWidth,           // Lateral distance between the left and right footprints (leg lengths).
  kSwingPassing,        // Fraction of the stride the swing foot has covered at passing (K3).
  kSwingLateral,        // Outward swing of the ankle at passing (leg lengths).
  kHeelStrikePitch,     // Foot pitch at contact, toes up positive (degrees).
  kPushOffPitch,        // Foot pitch at the opposite contact (K2), toes up positive (degrees).
  kSwingFootPitch,      // Foot pitch at passing (degrees).
  kPushOffToeBend,      // Toe bend at K2, toes up positive (degrees).
  kPelvisDrop,          // Pelvis lowered from its rest height at contact (leg lengths).
  kPelvisBob,           // Pelvis rise from contact to passing (leg lengths).
  kPelvisSurge,         // Pelvis ahead of steady progression at contact, behind at passing (leg lengths).
  kPelvisLead,          // Pelvis ahead of the stance ankle at mid-stance (leg lengths).
  kPelvisSway,          // Pelvis shift toward the stance foot at passing (leg lengths).
  kPelvisYaw,           // Pelvis rotation bringing the leading hip forward at contact (degrees).
  kPelvisRoll,          // Pelvis drop on the swing side at passing (degrees).
  kPelvisTilt,          // Forward pelvis tilt at contact, backward at passing (degrees).
  kSpineLean,           // Forward lean of the chest relative to the pelvis (degrees).
  kSpineTwist,          // Chest counter-rotation against the pelvis at contact (degrees).
  kSpineSideBend,       // Chest bend toward the stance side at passing (degrees).
  kHeadPitch,           // Head pitch relative to the chest, nose down positive (degrees).
  kArmSwing,            // Arm swing amplitude about the shoulder (degrees).
  kArmForward,          // Mean forward angle of the swinging arm (degrees).
  kArmAbduction,        // Arm held out from the trunk (degrees).
  kElbowFlex,           // Elbow bend with the arm back (degrees).
  kElbowSwing,          // Extra elbow bend with the arm forward (degrees).
};

// The 21 animated channels. "Sided" channels drive one limb per side; the others drive centre joints.
enum WalkChannel : int {
  kChFootProgress = 0,  // Swing-foot travel along the stride, 0..1 (sided).
  kChFootLift,          // Ankle height above its planted height (sided).
  kChFootLateral,       // Outward swing of the ankle (sided).
  kChFootPitch,         // Foot pitch (sided).
  kChToePitch,          // Toe bend (sided).
  kChPelvisSurge,       // Pelvis forward offset from steady progression.
  kChPelvisHeight,      // Pelvis height offset from rest.
  kChPelvisSway,        // Pelvis lateral offset.
  kChPelvisYaw,
  kChPelvisRoll,
  kChPelvisTilt,
  kChSpinePitch,        // Chest pitch relative to the pelvis (spreads over the spine chain).
  kChSpineTwist,
  kChSpineSideBend,
  kChHeadPitch,         // Head (and neck) pitch: shares the gaze stabilisation with the spine.
  kChHeadYaw,
  kChShoulderSwing,     // Upper-arm swing in the sagittal plane (sided).
  kChShoulderAbduction, // Upper-arm abduction; hangs against the trunk's side roll (sided).
  kChElbowFlex,         // (sided)
  kChClavicleSwing,     // Clavicle protraction following the arm (scapulohumeral rhythm) (sided).
  kChWristFlex,         // Wrist flexion trailing the elbow (sided).
};

// One row of the table.
struct ParamSpec {
  const char* name;          // Stable snake_case name; files and the CLI use it.
  ParamKind kind;
  ParamUnit unit;
  double lower;
  double upper;
  double default_value;
  const char* description;   // One sentence for the docs.
  int channel;               // Timing: its channel. Keyframe: -1.
  int interval;              // Timing: 0..3. Keyframe: -1.
  bool ease_in;              // Timing: true = ease into key interval + 1, false = ease out of key interval.
};

// The table, kParamCount rows in vector order. Built once; valid for the program's lifetime.
const std::vector<ParamSpec>& ParamTable();
const ParamSpec& Param(int index);
// Index of a parameter by name, -1 when unknown.
int FindParam(const std::string& name);
// Defaults of all parameters, in vector order.
std::vector<double> DefaultParams();

const char* ParamKindName(ParamKind kind);   // "keyframe" / "timing".
const char* ParamUnitName(ParamUnit unit);   // "leg_length" / "deg" / "fraction" / "ease".
const char* ChannelName(int channel);        // e.g. "foot_lift".
bool ChannelIsSided(int channel);
const char* KeyName(int key);                // "left_contact", "right_passing", ...

inline int TimingParamIndex(int channel, int interval, bool ease_in) {
  return kKeyParamCount + (channel * kIntervalCount + interval) * 2 + (ease_in ? 1 : 0);
}

// Throws walktune::Error when `count` != kParamCount or a value is not finite or out of its bounds;
// the message names the parameter (and starts with `context`, e.g. a file name, when given).
void ValidateParams(const double* values, int count, const std::string& context = "");
// Same check without throwing: returns "" when valid, else the message.
std::string CheckParams(const double* values, int count);

// Which parts of the motion a parameter changes, for cheap re-evaluation after a one-parameter move.
// The procedure is frame-local (a frame depends only on the parameters and its phase), so the frames
// to recompute are those whose phase lies in `phase_intervals` and the joints those of `groups`.
enum JointGroup : uint32_t {
  kGroupRoot = 1u << 0,      // The pelvis joint (root translation and rotation).
  kGroupLeftLeg = 1u << 1,   // Left hip, knee, ankle, toe.
  kGroupRightLeg = 1u << 2,
  kGroupTrunk = 1u << 3,     // Spine chain, neck chain, head.
  kGroupLeftArm = 1u << 4,   // Left clavicle, shoulder, elbow, wrist.
  kGroupRightArm = 1u << 5,
  kAllGroups = (1u << 6) - 1,
};

struct ParamInfluence {
  uint32_t channels = 0;         // Bit c set: the parameter enters channel c.
  uint32_t phase_intervals = 0;  // Bit i set: frames with phase in [i/4, (i+1)/4) may change.
  uint32_t groups = 0;           // JointGroup bits whose local poses may change.
};

// Influence of parameter `index`. Timing parameters touch only their interval (and its mirror half a
// cycle later); keyframe parameters move key values and tangents, so they touch every interval.
ParamInfluence Influence(int index);
// Joint groups whose local poses a channel writes (pelvis channels and foot channels write the legs
// too, because the legs are solved by IK against the pelvis; the pelvis height also depends on the
// foot channels through the reach limit).
uint32_t ChannelGroups(int channel);
// Phase interval (0..3) of frame `frame` of a cycle sampled with `frames_per_cycle` frames
// (frame k has phase (k mod frames_per_cycle) / frames_per_cycle).
int FrameInterval(int frame, int frames_per_cycle);
// Frames [*first, *end) of one cycle whose phase lies in interval `interval`.
void IntervalFrames(int interval, int frames_per_cycle, int* first, int* end);

}  // namespace walktune
