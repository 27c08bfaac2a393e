#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "test_paths.h"
#include "walktune/bvh/bvh_reader.h"
#include "walktune/objective/clip_fit.h"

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

inline int MiddleCycle(const ClipFit& fit) { return int(fit.gait.cycles.size()) / 2; }

}  // namespace walktune::testing
