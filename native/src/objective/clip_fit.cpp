#include "walktune/objective/clip_fit.h"

#include "walktune/anim/local_to_model_job.h"
#include "walktune/error.h"

namespace walktune {

ClipFit PrepareClipFit(const ImportedClip& clip, const std::string& role_preset, const GaitOptions& gait_options) {
  ClipFit fit;
  fit.source = clip.source;
  fit.skeleton = clip.skeleton;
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
  fit.world_positions = ComputeModelPositions(clip.skeleton, clip.motion);
  fit.gait = AnalyzeGait(fit.skeleton, fit.roles, fit.world_positions, fit.frame_count, fit.fps, gait_options);
  if (fit.gait.cycles.empty())
    throw Error(clip.source, 0, "no complete gait cycle (heel strike to heel strike of one foot) was found");
  return fit;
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
