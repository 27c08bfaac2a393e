#include "walktune/objective/clip_fit.h"

#include <cmath>
#include <limits>

#include "walktune/anim/local_to_model_job.h"
#include "walktune/error.h"
#include "walktune/skeleton/standing_pose.h"

namespace walktune {

ClipFit PrepareClipFit(const ImportedClip& clip, const std::string& role_preset, const GaitOptions& gait_options) {
  ClipFit fit;
  fit.source = clip.source;
  fit.frame_count = clip.motion.frame_count;
  fit.fps = clip.motion.fps;
  fit.roles = MapRoles(clip.skeleton.names, clip.skeleton.parents, role_preset);
  std::vector<std::string> missing;
  if (!fit.roles.IsComplete(&missing)) {
    std::string list;
    for (const std::string& m : missing) list += (list.empty() ? "" : ", ") + m;
    throw Error(clip.source, 0, "the skeleton lacks joint roles the walk needs (" + list + "); preset '" +
                                    fit.roles.preset + "' matched");
  }
  // The procedure and the gait analysis read rest geometry: they get the standing skeleton, whatever
  // rest pose the file has. World positions are the same on both.
  fit.skeleton = StandingSkeleton(clip.skeleton, StandingRotationsOf(clip, fit.roles));
  fit.world_positions = ComputeModelPositions(clip.skeleton, clip.motion);
  fit.gait = AnalyzeGait(fit.skeleton, fit.roles, fit.world_positions, fit.frame_count, fit.fps, gait_options);
  if (fit.gait.cycles.empty())
    throw Error(clip.source, 0, "no complete gait cycle (heel strike to heel strike of one foot) was found");
  return fit;
}

int SteadiestCycle(const ClipFit& fit) {
  const int J = fit.skeleton.joint_count();
  const int n = int(fit.gait.cycles.size());
  const std::vector<char> body = BodyJoints(fit.skeleton.parents, fit.roles);
  int best = -1;
  double best_defect = std::numeric_limits<double>::infinity();
  int best_offset = 0;
  for (int c = 0; c < n; ++c) {
    const GaitCycle& cycle = fit.gait.cycles[size_t(c)];
    if (cycle.start_frame < 0 || cycle.end_frame >= fit.frame_count || cycle.end_frame <= cycle.start_frame) continue;
    if (!FindCycleFootprints(fit.gait, cycle).complete()) continue;
    const Eigen::Vector3d* a = &fit.world_positions[size_t(cycle.start_frame) * J];
    const Eigen::Vector3d* b = &fit.world_positions[size_t(cycle.end_frame) * J];
    const int ankle = fit.roles.limb(cycle.foot).ankle;
    const Eigen::Vector3d stride = b[ankle] - a[ankle];
    double defect = 0.0;
    int counted = 0;
    for (int j = 0; j < J; ++j) {
      if (!body[size_t(j)]) continue;  // A placeholder root stays behind: not the walker's defect.
      defect += (b[j] - a[j] - stride).norm();
      ++counted;
    }
    defect /= counted;
    // Within a tenth of a millimetre counts as a tie: then the cycle nearer the middle wins.
    const int offset = std::abs(c - n / 2);
    if (defect < best_defect - 1e-4 || (std::abs(defect - best_defect) <= 1e-4 && offset < best_offset)) {
      best = c;
      best_defect = defect;
      best_offset = offset;
    }
  }
  return best >= 0 ? best : n / 2;
}

std::unique_ptr<WalkObjective> MakeCycleObjective(const ClipFit& fit, int cycle_index,
                                                  const CycleTargetOptions& target_options,
                                                  const JointWeightOptions& weight_options) {
  CycleTarget target;
  try {
    target = PrepareCycleTarget(fit.skeleton, fit.roles, fit.world_positions, fit.frame_count, fit.fps, fit.gait,
                                cycle_index, target_options);
  } catch (const Error& e) {
    throw Error(fit.source, 0, e.message());
  }
  return std::make_unique<WalkObjective>(fit.skeleton, fit.roles, std::move(target),
                                         JointWeights(fit.skeleton, fit.roles, weight_options));
}

}  // namespace walktune
