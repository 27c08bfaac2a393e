#include "walktune/anim/local_to_model_job.h"

#include <algorithm>
#include <string>
#include <vector>

#include "walktune/error.h"

namespace walktune {
namespace {

// The skeleton's arrays agree in length and parents come before children, so one forward pass over
// the parents array sees every parent's world transform before its children need it.
bool SkeletonIsValid(const Skeleton& s) {
  const size_t n = s.names.size();
  if (s.parents.size() != n || s.rest_translations.size() != n || s.rest_rotations.size() != n)
    return false;
  for (size_t i = 0; i < n; ++i)
    if (s.parents[i] < -1 || s.parents[i] >= int(i)) return false;
  return true;
}

// BVH skeletons have identity rest rotations; skipping that product saves a quarter of the work.
bool RestIsIdentity(const Skeleton& s) {
  for (const Eigen::Quaterniond& q : s.rest_rotations)
    if (q.w() != 1.0 || q.x() != 0.0 || q.y() != 0.0 || q.z() != 0.0) return false;
  return true;
}

// The hot loop: no checks, no allocation. world_rotations is scratch (or the caller's output).
template <bool kHasRest>
inline void RunForwardKinematics(const int* parents, const Eigen::Quaterniond* rest_rotations,
                                 int joint_count, const Eigen::Vector3d* translations,
                                 const Eigen::Quaterniond* rotations, Eigen::Vector3d* world_positions,
                                 Eigen::Quaterniond* world_rotations) {
  for (int i = 0; i < joint_count; ++i) {
    const Eigen::Quaterniond local = kHasRest ? Eigen::Quaterniond(rest_rotations[i] * rotations[i]) : rotations[i];
    const int p = parents[i];
    if (p < 0) {
      world_positions[i] = translations[i];
      world_rotations[i] = local;
    } else {
      world_positions[i] = world_positions[p] + world_rotations[p] * translations[i];
      world_rotations[i] = world_rotations[p] * local;
    }
  }
}

void RunForwardKinematics(bool has_rest, const int* parents, const Eigen::Quaterniond* rest_rotations,
                          int joint_count, const Eigen::Vector3d* translations,
                          const Eigen::Quaterniond* rotations, Eigen::Vector3d* world_positions,
                          Eigen::Quaterniond* world_rotations) {
  if (has_rest)
    RunForwardKinematics<true>(parents, rest_rotations, joint_count, translations, rotations,
                               world_positions, world_rotations);
  else
    RunForwardKinematics<false>(parents, rest_rotations, joint_count, translations, rotations,
                                world_positions, world_rotations);
}

}  // namespace

bool LocalToModelJob::Validate() const {
  return skeleton != nullptr && translations != nullptr && rotations != nullptr &&
         out_positions != nullptr && SkeletonIsValid(*skeleton);
}

bool LocalToModelJob::Run() const {
  if (!Validate()) return false;
  const int n = skeleton->joint_count();
  Eigen::Quaterniond* world_rotations = out_rotations;
  // World rotations are needed for the chain even when the caller does not want them; a per-thread
  // buffer that only grows keeps Run() free of allocation after the first call.
  thread_local std::vector<Eigen::Quaterniond> scratch;
  if (world_rotations == nullptr) {
    if (scratch.size() < size_t(n)) scratch.resize(size_t(n));
    world_rotations = scratch.data();
  }
  RunForwardKinematics(!RestIsIdentity(*skeleton), skeleton->parents.data(),
                       skeleton->rest_rotations.data(), n, translations, rotations, out_positions,
                       world_rotations);
  return true;
}

void ComputeModelPositions(const Skeleton& skeleton, const Motion& motion, int first_frame,
                           int frame_count, Eigen::Vector3d* out_positions) {
  if (!SkeletonIsValid(skeleton))
    throw Error("ComputeModelPositions: skeleton arrays differ in length or a joint's parent does "
                "not come before it");
  const int n = skeleton.joint_count();
  if (motion.joint_count != n)
    throw Error("ComputeModelPositions: motion has " + std::to_string(motion.joint_count) +
                " joints per frame, skeleton has " + std::to_string(n));
  const size_t expected = size_t(motion.frame_count) * size_t(n);
  if (motion.frame_count < 0 || motion.translations.size() != expected ||
      motion.rotations.size() != expected)
    throw Error("ComputeModelPositions: motion arrays do not hold frame_count x joint_count entries");
  if (first_frame < 0 || frame_count < 0 || first_frame + frame_count > motion.frame_count)
    throw Error("ComputeModelPositions: frames [" + std::to_string(first_frame) + ", " +
                std::to_string(first_frame + frame_count) + ") are outside the motion's " +
                std::to_string(motion.frame_count) + " frames");
  if (frame_count > 0 && out_positions == nullptr)
    throw Error("ComputeModelPositions: no output buffer");
  // One scratch buffer for the whole range: frames are independent, so callers may split the range
  // across threads, each with its own call.
  std::vector<Eigen::Quaterniond> world_rotations(static_cast<size_t>(n));
  const int* parents = skeleton.parents.data();
  const Eigen::Quaterniond* rest = skeleton.rest_rotations.data();
  const bool has_rest = !RestIsIdentity(skeleton);
  for (int f = first_frame; f < first_frame + frame_count; ++f) {
    const size_t at = size_t(f) * n;
    RunForwardKinematics(has_rest, parents, rest, n, motion.translations.data() + at,
                         motion.rotations.data() + at,
                         out_positions + size_t(f - first_frame) * n, world_rotations.data());
  }
}

std::vector<Eigen::Vector3d> ComputeModelPositions(const Skeleton& skeleton, const Motion& motion) {
  std::vector<Eigen::Vector3d> out(size_t(std::max(0, motion.frame_count)) * size_t(skeleton.joint_count()));
  ComputeModelPositions(skeleton, motion, 0, motion.frame_count, out.data());
  return out;
}

Eigen::Vector3d EndSitePosition(const Skeleton& skeleton, int joint, const Eigen::Vector3d& world_pos,
                                const Eigen::Quaterniond& world_rot) {
  if (joint < 0 || joint >= skeleton.joint_count() || size_t(joint) >= skeleton.end_sites.size() ||
      size_t(joint) >= skeleton.has_end_site.size())
    throw Error("EndSitePosition: joint " + std::to_string(joint) + " is not in the skeleton's " +
                std::to_string(skeleton.joint_count()) + " joints");
  // A joint without an end site ends at itself, so callers can ask for every joint's tip alike.
  if (!skeleton.has_end_site[joint]) return world_pos;
  return world_pos + world_rot * skeleton.end_sites[joint];
}

}  // namespace walktune
