#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "walktune/gait/gait_analysis.h"
#include "walktune/objective/cycle_target.h"
#include "walktune/objective/joint_weights.h"
#include "walktune/objective/walk_objective.h"
#include "walktune/skeleton/clip_import.h"
#include "walktune/skeleton/roles.h"

namespace walktune {

// What fitting a clip needs once, whatever cycle is fitted: roles, world positions and gait analysis.
struct ClipFit {
  Skeleton skeleton;
  RoleMap roles;
  std::vector<Eigen::Vector3d> world_positions;  // [frame * joint_count + joint].
  int frame_count = 0;
  double fps = 0.0;
  GaitAnalysis gait;
  std::string source;
};

// Maps roles (preset "auto" detects), runs FK and the gait analysis. Throws walktune::Error naming the
// clip when roles the procedure needs are missing or the clip holds no complete gait cycle.
ClipFit PrepareClipFit(const ImportedClip& clip, const std::string& role_preset = "auto",
                       const GaitOptions& gait_options = {});

// The objective of one cycle of a prepared clip.
std::unique_ptr<WalkObjective> MakeCycleObjective(const ClipFit& fit, int cycle_index,
                                                  const CycleTargetOptions& target_options = {},
                                                  const JointWeightOptions& weight_options = {});

}  // namespace walktune
