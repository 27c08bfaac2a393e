#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "channel_curves.h"
#include "joint_pass_kernel.h"
#include "walk_actions.h"
#include "walk_frame.h"
#include "walktune/error.h"
#include "walktune/procedure/walk_procedure.h"

namespace walktune {
namespace {

using procedure_internal::Action;
using procedure_internal::ChannelCurves;
using procedure_internal::AxisAngle;
using procedure_internal::FrameTargets;
using procedure_internal::kDeg;

// Where a frame's channels are sampled: the left side and the centre at the frame's time, the right
// side half a cycle earlier, the centre's mirror half a cycle later.
struct FramePhases {
  procedure_internal::PhasePoint at, before, after;
};

FramePhases PhasesAt(double time) {
  return {procedure_internal::AtPhase(time), procedure_internal::AtPhase(time - 0.5),
          procedure_internal::AtPhase(time + 0.5)};
}

// The phases of frame `frame` of a walk with `frames_per_cycle` frames per cycle (time frame / K). They
// do not depend on the parameters, so the first cycle's are kept per thread for the last K used.
const FramePhases& PhasesOfFrame(int frame, int frames_per_cycle, FramePhases* scratch) {
  thread_local std::vector<FramePhases> first_cycle;
  thread_local int cycle_frames = 0;
  const double time = double(frame) / double(frames_per_cycle);
  if (frame >= frames_per_cycle) return *scratch = PhasesAt(time);
  if (cycle_frames != frames_per_cycle) {
    first_cycle.resize(size_t(frames_per_cycle));
    for (int k = 0; k < frames_per_cycle; ++k) first_cycle[size_t(k)] = PhasesAt(double(k) / double(frames_per_cycle));
    cycle_frames = frames_per_cycle;
  }
  return first_cycle[size_t(frame)];
}

// Channels (bit c = channel c) for which `is` holds, computed once per predicate.
template <bool (*is)(int)>
uint32_t ChannelMask() {
  static const uint32_t mask = [] {
    uint32_t m = 0;
    for (int ch = 0; ch < kChannelCount; ++ch) m |= is(ch) ? 1u << ch : 0u;
    return m;
  }();
  return mask;
}

// Samples `channels` of a frame at its phases: a sided channel's left curve at each side's own phase,
// a centre channel as ChannelCurves::Value combines it.
void SampleChannels(const ChannelCurves& c, const FramePhases& ph, uint32_t channels, WalkChannelSamples* v) {
  const uint32_t sided = ChannelMask<ChannelIsSided>(), odd = ChannelMask<procedure_internal::ChannelIsOdd>();
  for (int ch = 0; ch < kChannelCount; ++ch) {
    const uint32_t bit = 1u << ch;
    if (!(channels & bit)) continue;
    if (sided & bit) {
      v->side[0][ch] = c.Left(ch, ph.at);
      v->side[1][ch] = c.Left(ch, ph.before);
    } else {
      // ChannelCurves::Value, operation for operation.
      const double mirrored = c.Left(ch, ph.after);
      v->centre[ch] = 0.5 * (c.Left(ch, ph.at) + ((odd & bit) ? -mirrored : mirrored));
    }
  }
}

// Parts of a frame's plan, each computed from its own channels (and the parameters the plan reads
// directly, which are all keyframe parameters). The feet and the arms are planned per side: a sided
// channel's timing moves one side's samples in a frame, and the other side's part stays as cached.
enum PlanPart : uint32_t {
  kPlanLeftFoot = 1u << 0,
  kPlanRightFoot = 1u << 1,
  kPlanPelvis = 1u << 2,  // Also reads the feet: the pelvis is lowered to keep them in reach.
  kPlanTrunk = 1u << 3,
  kPlanLeftArm = 1u << 4,
  kPlanRightArm = 1u << 5,
  kPlanFeet = kPlanLeftFoot | kPlanRightFoot,
  kPlanArms = kPlanLeftArm | kPlanRightArm,
  kPlanAll = (1u << 6) - 1,
};

uint32_t ChannelRange(int first, int last) {
  uint32_t channels = 0;
  for (int c = first; c <= last; ++c) channels |= 1u << c;
  return channels;
}

// What a frame's plan needs for `groups`: feet and pelvis always (the pelvis height depends on the
// feet), the trunk for the trunk and the arms (which hang from the chest), each arm for its own group.
uint32_t PartsForGroups(uint32_t groups) {
  uint32_t parts = kPlanFeet | kPlanPelvis;
  if (groups & (kGroupTrunk | kGroupLeftArm | kGroupRightArm)) parts |= kPlanTrunk;
  if (groups & kGroupLeftArm) parts |= kPlanLeftArm;
  if (groups & kGroupRightArm) parts |= kPlanRightArm;
  return parts;
}

// Part (of side 0; shift by one for side 1) that a sided channel's samples feed, and part that a
// centre channel's sample feeds.
uint32_t SidedPart(int channel) { return channel <= kChToePitch ? kPlanLeftFoot : kPlanLeftArm; }
uint32_t CentrePart(int channel) { return channel <= kChPelvisTilt ? kPlanPelvis : kPlanTrunk; }

// Parts whose channels are among `channels`.
uint32_t PartsOfChannels(uint32_t channels) {
  uint32_t parts = 0;
  if (channels & ChannelRange(kChFootProgress, kChToePitch)) parts |= kPlanFeet | kPlanPelvis;
  if (channels & ChannelRange(kChPelvisSurge, kChPelvisTilt)) parts |= kPlanPelvis;
  if (channels & ChannelRange(kChSpinePitch, kChHeadYaw)) parts |= kPlanTrunk;
  if (channels & ChannelRange(kChShoulderSwing, kChWristFlex)) parts |= kPlanArms;
  return parts;
}

// Channels the parts read.
uint32_t ChannelsOfParts(uint32_t parts) {
  uint32_t channels = 0;
  if (parts & (kPlanFeet | kPlanPelvis)) channels |= ChannelRange(kChFootProgress, kChPelvisTilt);
  if (parts & kPlanTrunk) channels |= ChannelRange(kChSpinePitch, kChHeadYaw);
  if (parts & kPlanArms) channels |= ChannelRange(kChShoulderSwing, kChWristFlex);
  return channels;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

// Resamples `channels` of the frame into the cached samples *v and returns the parts whose inputs
// changed: the parts of every channel whose sample differs from the cached one in any bit (a part
// planned from the same bits is the same bits, so the others keep their cached plan). The pelvis also
// reads the feet.
uint32_t ResampleChanged(const ChannelCurves& c, const FramePhases& ph, uint32_t channels, WalkChannelSamples* v) {
  WalkChannelSamples fresh;
  SampleChannels(c, ph, channels, &fresh);
  const uint32_t sided = ChannelMask<ChannelIsSided>();
  uint32_t changed = 0;
  for (int ch = 0; ch < kChannelCount; ++ch) {
    if (!(channels & (1u << ch))) continue;
    if (sided & (1u << ch)) {
      for (int s = 0; s < 2; ++s) {
        if (SameBits(fresh.side[s][ch], v->side[s][ch])) continue;
        v->side[s][ch] = fresh.side[s][ch];
        changed |= SidedPart(ch) << s;
      }
    } else if (!SameBits(fresh.centre[ch], v->centre[ch])) {
      v->centre[ch] = fresh.centre[ch];
      changed |= CentrePart(ch);
    }
  }
  if (changed & kPlanFeet) changed |= kPlanPelvis;
  return changed;
}

// Plans the `parts` of one frame from its channel values.
void PlanFrame(const WalkRig& rig, const WalkChannelSamples& v, const double* p, double time, uint32_t parts,
               FrameTargets* f, procedure_internal::HalfAngleMemo* memo) {
  const double leg = rig.leg_length_m;
  const double L = p[kStepLength] * leg;
  const double half_width = 0.5 * p[kStepWidth] * leg;
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY();

  // Feet: the right side reads the left curves half a cycle later, mirrored in x.
  for (int s = 0; s < 2; ++s) {
    if (!(parts & (kPlanLeftFoot << s))) continue;
    const double sigma = s == 0 ? 1.0 : -1.0;
    const double base = s == 0 ? 0.0 : L;
    const double* left = v.side[s];
    const double progress = left[kChFootProgress];
    const double lift = left[kChFootLift] * leg;
    const double lateral = left[kChFootLateral] * leg;
    f->ankle[s] = Eigen::Vector3d(-sigma * (half_width + lateral), base + 2.0 * L * progress,
                                  rig.ankle_height_m[s] + lift);
    const double pitch = left[kChFootPitch] * kDeg;
    f->foot[s] = AxisAngle(pitch, X, memo, procedure_internal::kRotFootPitch + s);
    f->toe[s] = f->foot[s] * AxisAngle(left[kChToePitch] * kDeg, X, memo, procedure_internal::kRotToePitch + s);
    const int toe_joint = rig.roles.side[s].toe;
    if (toe_joint >= 0 && pitch < 0.0) {
      // Toes down, the foot rolls over its ball (heel off) instead of pushing the toe into the ground.
      // The roll sets in smoothly over the first few degrees, so the ankle starts moving without a
      // velocity jump when the pitch passes zero, and fades out as the foot lifts into its swing.
      const Eigen::Vector3d o = rig.faced_rest_positions[size_t(toe_joint)] -
                                rig.faced_rest_positions[size_t(rig.roles.side[s].ankle)];
      const double lift_rel = std::clamp(left[kChFootLift] / p[kStepHeight], 0.0, 1.0);
      const double u = std::min(1.0, -pitch / procedure_internal::kRollOnsetRad);
      const double onset = u * u * (3.0 - 2.0 * u);
      f->ankle[s] += (onset * (1.0 - lift_rel)) * (o - f->foot[s] * o);
    }
  }
  for (int s = 0; s < 2; ++s)
    if (parts & (kPlanLeftArm << s)) procedure_internal::SetArmTargets(v.side[s], s, f, memo);

  // Pelvis: steady progression (the lead ahead of the left ankle at left mid-stance) plus the channel
  // offsets.
  if (parts & kPlanPelvis) {
    Eigen::Quaterniond yaw_rotation;
    f->pelvis_delta = procedure_internal::PelvisRotation(v.centre, &yaw_rotation, memo);
    Eigen::Vector3d pelvis(-v.centre[kChPelvisSway] * leg,
                           2.0 * L * time - 0.5 * L + (v.centre[kChPelvisSurge] + p[kPelvisLead]) * leg,
                           rig.rest_pelvis_height_m + v.centre[kChPelvisHeight] * leg);
    procedure_internal::LimitPelvisReach(rig, f->pelvis_delta, f->ankle, &pelvis);
    f->pelvis = pelvis;
    const Eigen::Vector3d pole = yaw_rotation * Y;  // Knees point where the pelvis faces.
    f->pole[0] = f->pole[1] = pole;
  }

  // Trunk: chest relative to the pelvis, shared evenly by the spine joints; head relative to the chest,
  // shared by the neck joints and the head.
  if (parts & kPlanTrunk) procedure_internal::SetTrunkTargets(rig, v.centre, f, memo);
}

}  // namespace

namespace procedure_internal {

void LimitPelvisReach(const WalkRig& rig, const Eigen::Quaterniond& pelvis_delta, const Eigen::Vector3d ankle[2],
                      Eigen::Vector3d* pelvis, double softness) {
  const Eigen::Vector3d pelvis_rest = rig.faced_rest_positions[size_t(rig.roles.pelvis)];
  double z_limit[2];
  for (int s = 0; s < 2; ++s) {
    const Eigen::Vector3d hip_offset =
        pelvis_delta * (rig.faced_rest_positions[size_t(rig.roles.side[s].hip)] - pelvis_rest);
    const Eigen::Vector3d hip = *pelvis + hip_offset;
    const double reach = kReachFraction * (rig.thigh_m[s] + rig.shin_m[s]);
    const double dx = ankle[s].x() - hip.x(), dy = ankle[s].y() - hip.y();
    const double horizontal2 = dx * dx + dy * dy;
    const double rise = horizontal2 < reach * reach ? std::sqrt(reach * reach - horizontal2) : 0.0;
    z_limit[s] = ankle[s].z() + rise - hip_offset.z();
  }
  const double k = softness * rig.leg_length_m;
  pelvis->z() = SoftMin(pelvis->z(), SoftMin(z_limit[0], z_limit[1], k), k);
}

void SetArmTargets(const double* left, int s, FrameTargets* f, HalfAngleMemo* memo) {
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  const double sigma = s == 0 ? 1.0 : -1.0;
  f->clavicle[s] = sigma * left[kChClavicleSwing] * kDeg;
  f->swing[s] = left[kChShoulderSwing] * kDeg;
  f->abduction[s] = sigma * left[kChShoulderAbduction] * kDeg;
  f->abducted_down[s] = AxisAngle(f->abduction[s], Y, memo, kRotAbduction + s) * Eigen::Vector3d(-Z);
  f->elbow[s] = left[kChElbowFlex] * kDeg;
  f->wrist[s] = left[kChWristFlex] * kDeg;
  f->clavicle_rotation[s] = AxisAngle(-f->clavicle[s], Z, memo, kRotClavicle + s);
  // Shoulder, elbow and wrist flex by the swing plus the joints above them.
  const double flex[3] = {f->swing[s], f->swing[s] + f->elbow[s], f->swing[s] + f->elbow[s] + f->wrist[s]};
  for (int a = 0; a < 3; ++a)
    f->arm_dir[s][a] = AxisAngle(flex[a], X, memo, kRotArmFlex + 3 * s + a) * f->abducted_down[s];
}

Eigen::Quaterniond PelvisRotation(const double* value, Eigen::Quaterniond* yaw_rotation, HalfAngleMemo* memo) {
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  // Computed once: the pelvis and the knee pole both turn by the yaw.
  *yaw_rotation = AxisAngle(-value[kChPelvisYaw] * kDeg, Z, memo, kRotPelvisYaw);
  return *yaw_rotation * AxisAngle(value[kChPelvisRoll] * kDeg, Y, memo, kRotPelvisRoll) *
         AxisAngle(-value[kChPelvisTilt] * kDeg, X, memo, kRotPelvisTilt);
}

void SetTrunkTargets(const WalkRig& rig, const double* value, FrameTargets* f, HalfAngleMemo* memo) {
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  const Eigen::Quaterniond chest = AxisAngle(-value[kChSpineTwist] * kDeg, Z, memo, kRotSpineTwist) *
                                   AxisAngle(-value[kChSpineSideBend] * kDeg, Y, memo, kRotSpineSideBend) *
                                   AxisAngle(-value[kChSpinePitch] * kDeg, X, memo, kRotSpinePitch);
  const Eigen::Quaterniond head = AxisAngle(-value[kChHeadYaw] * kDeg, Z, memo, kRotHeadYaw) *
                                  AxisAngle(-value[kChHeadPitch] * kDeg, X, memo, kRotHeadPitch);
  f->spine_total = chest;
  const Eigen::AngleAxisd chest_aa(chest), head_aa(head);
  const double spine_n = rig.roles.spine.empty() ? 1.0 : double(rig.roles.spine.size());
  const double neck_n = double(rig.roles.neck.size() + 1);
  f->spine_step = AxisAngle(chest_aa.angle() / spine_n, chest_aa.axis());
  f->neck_step = AxisAngle(head_aa.angle() / neck_n, head_aa.axis());
}

}  // namespace procedure_internal

bool PlanReadsParam(int index) {
  return index == kStepLength || index == kStepWidth || index == kStepHeight || index == kPelvisLead;
}

bool WalkPoseJob::Validate() const {
  if (rig == nullptr || rig->skeleton == nullptr || params == nullptr) return false;
  if (rig->joint_count <= 0 || rig->joint_count > kMaxWalkJoints ||
      rig->skeleton->joint_count() != rig->joint_count || int(rig->action.size()) != rig->joint_count ||
      int(rig->skeleton->rest_rotations.size()) != rig->joint_count)
    return false;
  if (frames_per_cycle < 4 || output_frames <= 0) return false;
  const bool eigen_output = out_translations != nullptr && out_rotations != nullptr;
  const bool field_output = out_translations == nullptr && out_rotations == nullptr && out_fields != nullptr &&
                            field_stride >= output_frames;
  if (!eigen_output && !field_output) return false;
  if (frames != nullptr) {
    if (frame_count < 0) return false;
    for (int k = 0; k < frame_count; ++k)
      if (frames[k] < 0 || frames[k] >= output_frames) return false;
  }
  return CheckParams(params, kParamCount).empty();
}

bool WalkPoseJob::Run() const {
  if (!Validate()) return false;
  const int count = frames ? frame_count : output_frames;
  // With a target cache, only the parts whose channels move are planned again (all of them when a
  // keyframe parameter may have moved), and of those only the ones whose samples changed in the frame;
  // without, what the groups need, from freshly sampled channels.
  const bool cached = channel_cache != nullptr && target_cache != nullptr;
  const bool only_changed = cached && !replan;
  const uint32_t parts = cached ? (replan ? kPlanAll : PartsOfChannels(resample_channels)) : PartsForGroups(groups);
  const uint32_t channels = channel_cache ? resample_channels : ChannelsOfParts(parts);
  ChannelCurves curves;
  curves.Build(params, channels);  // Only the channels sampled.
  procedure_internal::PoseSink sink;
  if (out_translations) {
    sink.t = out_translations;
    sink.r = out_rotations;
    sink.joint_count = size_t(rig->joint_count);
  } else {
    sink.fields = out_fields;
    sink.stride = size_t(field_stride);
  }
  // With caches, the plan's rotations go through a per-thread memo per frame (filled by every run,
  // read by the runs that replan only what changed: a proposal's).
  constexpr int kMemoFrames = 1024;
  thread_local std::vector<procedure_internal::HalfAngleMemo> memo_of_frame;
  std::vector<procedure_internal::HalfAngleMemo>* memos = nullptr;
  if (cached && output_frames <= kMemoFrames) {
    if (memo_of_frame.size() < size_t(output_frames)) memo_of_frame.resize(size_t(output_frames));
    memos = &memo_of_frame;
  }
  // Frames are planned one by one and posed a block at a time.
  constexpr int kBlock = 4 * procedure_internal::kPassLanes;
  FrameTargets targets[kBlock];
  const FrameTargets* planned[kBlock];
  int block_frames[kBlock];
  WalkChannelSamples local;
  for (int first = 0; first < count; first += kBlock) {
    const int n = std::min(kBlock, count - first);
    for (int i = 0; i < n; ++i) {
      const int frame = frames ? frames[first + i] : first + i;
      const double time = double(frame) / double(frames_per_cycle);
      WalkChannelSamples* samples = channel_cache ? channel_cache + frame : &local;
      uint32_t frame_parts = parts;
      FramePhases scratch;
      const FramePhases& phases = PhasesOfFrame(frame, frames_per_cycle, &scratch);
      if (only_changed)
        frame_parts &= ResampleChanged(curves, phases, channels, samples);
      else
        SampleChannels(curves, phases, channels, samples);
      FrameTargets* f = cached ? target_cache + frame : &targets[i];
      procedure_internal::HalfAngleMemo* memo = nullptr;
      if (memos) {
        memo = &(*memos)[size_t(frame)];
        memo->lookup = only_changed;
      }
      PlanFrame(*rig, *samples, params, time, frame_parts, f, memo);
      planned[i] = f;
      block_frames[i] = frame;
    }
    procedure_internal::EvaluateFrames(*rig, planned, block_frames, n, groups, sink);
  }
  return true;
}

Motion SynthesizeWalk(const WalkRig& rig, const std::vector<double>& params, int cycles, int frames_per_cycle,
                      double fps) {
  ValidateParams(params.data(), int(params.size()));
  if (cycles < 1) throw Error("walk synthesis: cycles must be at least 1 (got " + std::to_string(cycles) + ")");
  if (frames_per_cycle < 4)
    throw Error("walk synthesis: frames per cycle must be at least 4 (got " + std::to_string(frames_per_cycle) + ")");
  if (!(fps > 0.0) || !std::isfinite(fps))
    throw Error("walk synthesis: fps must be a positive number (got " + std::to_string(fps) + ")");
  if (double(cycles) * double(frames_per_cycle) * double(rig.joint_count) > 2e8)
    throw Error("walk synthesis: " + std::to_string(cycles) + " cycles of " + std::to_string(frames_per_cycle) +
                " frames is too long a walk");
  Motion m;
  m.frame_count = cycles * frames_per_cycle;
  m.joint_count = rig.joint_count;
  m.fps = fps;
  m.translations.assign(size_t(m.frame_count) * size_t(m.joint_count), Eigen::Vector3d::Zero());
  m.rotations.assign(size_t(m.frame_count) * size_t(m.joint_count), Eigen::Quaterniond::Identity());
  WalkPoseJob job;
  job.rig = &rig;
  job.params = params.data();
  job.frames_per_cycle = frames_per_cycle;
  job.output_frames = m.frame_count;
  job.out_translations = m.translations.data();
  job.out_rotations = m.rotations.data();
  if (!job.Run()) throw Error("walk synthesis: the rig is not valid for the pose job");
  return m;
}

}  // namespace walktune
