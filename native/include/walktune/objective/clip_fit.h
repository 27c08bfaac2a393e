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

// The cycle tuned when none is named: the steadiest one, whose last pose repeats its first most
// closely. A cycle is compared with its own ends because the procedure is periodic: whatever differs
// between the two ends (gait initiation, speeding up, a turn, a change of ground) is error no parameter
// set can remove, and a cycle with little of it is the most representative sample of the walk. The
// defect is the mean over joints of |p(end) - p(start) - (a(end) - a(start))|, a the cycle foot's ankle
// (so the stride itself is not counted); ties go to the cycle nearest the middle one (index n / 2). Only
// cycles with the footprints a target needs (FindCycleFootprints) are candidates.
int SteadiestCycle(const ClipFit& fit);

// The objective of one cycle of a prepared clip.
std::unique_ptr<WalkObjective> MakeCycleObjective(const ClipFit& fit, int cycle_index,
                                                  const CycleTargetOptions& target_options = {},
                                                  const JointWeightOptions& weight_options = {});

}  // namespace walktune
