#include "walktune/objective/cycle_target.h"

#include <cmath>
#include <string>

#include "walktune/error.h"

namespace walktune {
namespace {

const FootContact* FindContact(const GaitAnalysis& gait, Side foot, int start_frame) {
  for (const FootContact& c : gait.contacts)
    if (c.foot == foot && c.start_frame == start_frame) return &c;
  return nullptr;
}

// The last contact of the other foot that starts inside (start, end): the footprint between the two
// heel strikes of the cycle foot.
const FootContact* OtherFootContact(const GaitAnalysis& gait, Side foot, int start, int end) {
  const FootContact* found = nullptr;
  for (const FootContact& c : gait.contacts)
    if (c.foot != foot && c.start_frame > start && c.start_frame < end) found = &c;
  return found;
}

}  // namespace

CycleFootprints FindCycleFootprints(const GaitAnalysis& gait, const GaitCycle& cycle) {
  CycleFootprints f;
  f.first = FindContact(gait, cycle.foot, cycle.start_frame);
  f.last = FindContact(gait, cycle.foot, cycle.end_frame);
  f.other = OtherFootContact(gait, cycle.foot, cycle.start_frame, cycle.end_frame);
  return f;
}

CycleTarget PrepareCycleTarget(const Skeleton& skeleton, const RoleMap& roles,
                               const std::vector<Eigen::Vector3d>& world_positions, int frame_count,
                               double fps, const GaitAnalysis& gait, int cycle_index,
                               const CycleTargetOptions& options) {
  const int K = options.frames_per_cycle;
  if (K < 8 || K % 2 != 0)
    throw Error("cycle target: frames_per_cycle must be even and at least 8 (got " + std::to_string(K) + ")");
  const int J = skeleton.joint_count();
  if (J == 0 || frame_count <= 0 || world_positions.size() != size_t(frame_count) * J)
    throw Error("cycle target: world positions do not match the skeleton (" + std::to_string(world_positions.size()) +
                " positions for " + std::to_string(frame_count) + " frames of " + std::to_string(J) + " joints)");
  if (!(fps > 0)) throw Error("cycle target: the clip's frame rate must be positive");
  const int cycles = int(gait.cycles.size());
  if (cycles == 0) throw Error("cycle target: the gait analysis found no complete gait cycle in the clip");
  if (cycle_index < 0 || cycle_index >= cycles)
    throw Error("cycle target: cycle " + std::to_string(cycle_index) + " does not exist (the clip has " +
                std::to_string(cycles) + " cycles, 0.." + std::to_string(cycles - 1) + ")");
  const GaitCycle& cycle = gait.cycles[cycle_index];
  const std::string where = "cycle " + std::to_string(cycle_index) + " (frames " + std::to_string(cycle.start_frame) +
                            ".." + std::to_string(cycle.end_frame) + ")";
  if (cycle.end_frame - cycle.start_frame < 4 || cycle.start_frame < 0 || cycle.end_frame >= frame_count)
    throw Error("cycle target: " + where + " is too short or outside the clip");

  const CycleFootprints footprints = FindCycleFootprints(gait, cycle);
  const FootContact *first = footprints.first, *last = footprints.last, *other = footprints.other;
  if (!footprints.complete())
    throw Error("cycle target: " + where + " lacks the footprints that bound it (heel strikes of both feet)");

  Eigen::Vector3d stride = last->position - first->position;
  stride.z() = 0.0;
  const double stride_m = stride.norm();
  if (stride_m < 1e-3) throw Error("cycle target: " + where + " does not travel forward (stride " +
                                   std::to_string(stride_m) + " m); it is not a walk cycle");
  const Eigen::Vector3d forward = stride / stride_m;
  // Right = forward x up; the character's left is -X in the walking frame.
  const Eigen::Vector3d right(forward.y(), -forward.x(), 0.0);

  CycleTarget t;
  t.frames_per_cycle = K;
  t.joint_count = J;
  t.cycle_index = cycle_index;
  t.foot = cycle.foot;
  t.start_frame = cycle.start_frame;
  t.end_frame = cycle.end_frame;
  t.phase_offset = cycle.foot == Side::kLeft ? 0.0 : 0.5;
  t.duration_s = double(cycle.end_frame - cycle.start_frame) / fps;
  t.stride_m = stride_m;
  t.leg_length_m = gait.leg_length_m > 0 ? gait.leg_length_m : LegLength(skeleton, roles);
  t.heading_rad = std::atan2(-forward.x(), forward.y());

  // The origin is where the procedure's footprints put it, with the two feet weighed equally. The
  // procedure's feet are symmetric: the left footprint at y = 0, the right half a stride ahead, both on
  // z = 0, midway laterally. A subject's are not quite: one step is a little longer than the other, one
  // ankle sits a little higher. Anchoring the frame on the cycle foot alone would hand all of that to
  // the other foot, and a cycle of the right foot and one of the left cut from the same walk would see
  // the body in different places relative to their origins. So each coordinate is split between the
  // feet: laterally the midpoint, forward the mean of the cycle foot's footprint and the other foot's
  // moved back half a stride, and the ground the mean of the two.
  const double lateral_mid = 0.5 * (right.dot(first->position) + right.dot(other->position));
  const double forward_mid = 0.5 * (forward.dot(first->position) + forward.dot(other->position) - 0.5 * stride_m);
  const double ground = 0.5 * (first->position.z() + other->position.z());
  t.origin = Eigen::Vector3d(right.x() * lateral_mid + forward.x() * forward_mid,
                             right.y() * lateral_mid + forward.y() * forward_mid, ground);

  int steps = 0;
  for (const Step& s : gait.steps)
    if (s.contact_frame > cycle.start_frame && s.contact_frame <= cycle.end_frame) {
      t.step_length_m += s.step_length_m;
      t.step_height_m += s.step_height_m;
      ++steps;
    }
  if (steps > 0) {
    t.step_length_m /= steps;
    t.step_height_m /= steps;
  } else {
    t.step_length_m = 0.5 * stride_m;
  }

  t.positions.resize(size_t(K) * J);
  const double span = double(cycle.end_frame - cycle.start_frame);
  for (int k = 0; k < K; ++k) {
    // Fraction of the MoCap cycle that target frame k (procedure phase k / K) falls on.
    double u = double(k) / K - t.phase_offset;
    if (u < 0) u += 1.0;
    const double f = cycle.start_frame + u * span;
    const int f0 = std::min(int(std::floor(f)), cycle.end_frame - 1);
    const double a = f - f0;
    const Eigen::Vector3d* p0 = &world_positions[size_t(f0) * J];
    const Eigen::Vector3d* p1 = &world_positions[size_t(f0 + 1) * J];
    for (int j = 0; j < J; ++j) {
      const Eigen::Vector3d d = (1.0 - a) * p0[j] + a * p1[j] - t.origin;
      t.positions[size_t(k) * J + j] =
          Eigen::Vector3d(right.dot(d), forward.dot(d) - u * stride_m, d.z());
    }
  }
  return t;
}

}  // namespace walktune
