#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <random>
#include <string>

#include "test_paths.h"
#include "walktune/bvh/bvh_reader.h"
#include "../procedure/procedure_fixtures.h"
#include "walktune/gait/gait_analysis.h"
#include "walktune/objective/clip_fit.h"
#include "walktune/objective/joint_weights.h"
#include "walktune/objective/walk_objective.h"
#include "walktune/procedure/walk_procedure.h"

namespace walktune::testing {

// One shared clip prepared for fitting, loaded once per test binary (parsing and gait analysis are the
// slow part and every test reads it only).
inline const ClipFit& SharedClipFit(const std::string& name = "cmu_02_01_walk.bvh") {
  static std::unique_ptr<ClipFit> fit;
  static std::string loaded;
  if (!fit || loaded != name) {
    const bvh::RawClip raw = bvh::ReadBvhFile(SharedClip(name));
    fit = std::make_unique<ClipFit>(PrepareClipFit(ImportClip(raw)));
    loaded = name;
  }
  return *fit;
}

// Target: the procedure's own positions at a random parameter set, jittered, so that every joint's
// distance is far from zero and its derivative smooth.
inline std::unique_ptr<WalkObjective> ObjectiveOn(const LoadedSkeleton& s, int frames, std::mt19937_64& rng) {
  const Skeleton& sk = s.clip.skeleton;
  CycleTarget t;
  t.frames_per_cycle = frames;
  t.joint_count = sk.joint_count();
  t.positions.assign(size_t(frames) * sk.joint_count(), Eigen::Vector3d::Zero());
  auto probe = std::make_unique<WalkObjective>(sk, s.roles, t, JointWeights(sk, s.roles));
  std::vector<double> x = DefaultParams();
  std::uniform_real_distribution<double> u(0.2, 0.8);
  for (int i = 0; i < kParamCount; ++i) x[i] = Param(i).lower + u(rng) * (Param(i).upper - Param(i).lower);
  probe->Reset(x);
  t.positions = probe->ProcedurePositions();
  std::normal_distribution<double> n(0.0, 0.03);
  for (auto& p : t.positions) p += Eigen::Vector3d(n(rng), n(rng), n(rng));
  return std::make_unique<WalkObjective>(sk, s.roles, t, JointWeights(sk, s.roles));
}

inline int MiddleCycle(const ClipFit& fit) { return int(fit.gait.cycles.size()) / 2; }

// A generated walk on the CMU-named fixture (exactly periodic: `cycles` cycles of `frames_per_cycle`
// frames at 120 fps) prepared for fitting; `edit` may change its world positions before the gait
// analysis runs.
inline ClipFit GeneratedWalkFit(int cycles, int frames_per_cycle,
                                const std::function<void(ClipFit&)>& edit = nullptr) {
  const auto s = LoadBvhSkeleton(FixtureSkeleton("cmu_like.bvh"));
  const WalkRig rig = BuildWalkRig(s.clip.skeleton, s.roles);
  const Motion m = SynthesizeWalk(rig, DefaultParams(), cycles, frames_per_cycle, 120.0);
  ClipFit fit;
  fit.skeleton = s.clip.skeleton;
  fit.roles = s.roles;
  fit.frame_count = m.frame_count;
  fit.fps = m.fps;
  fit.world_positions = WorldPositions(fit.skeleton, m);
  if (edit) edit(fit);
  GaitOptions options;
  options.first_frame = 0;
  fit.gait = AnalyzeGait(fit.skeleton, fit.roles, fit.world_positions, fit.frame_count, fit.fps, options);
  return fit;
}

}  // namespace walktune::testing
