// Short plants on a raised block: stepping up onto a box with both feet and down again, the second
// foot stands on the box for a fraction of a second. Every plant must be found at its own height, so
// that the rise of the steps onto and off the box is measured from the box and not from the floor.

#include <gtest/gtest.h>

#include <ostream>
#include <string>
#include <vector>

#include "box_step_walk.h"
#include "walktune/gait/gait_analysis.h"

namespace walktune {
namespace {

using testing::PlantedWalk;
using testing::Plant;

struct BoxCase {
  double height, brief_seconds, down_reach, swing_seconds;
};

std::string Describe(const BoxCase& c) {
  return "block " + std::to_string(c.height) + " m, double stance " + std::to_string(c.brief_seconds) +
         " s, step down reaching " + std::to_string(c.down_reach) + " m in " +
         std::to_string(c.swing_seconds) + " s";
}

void PrintTo(const BoxCase& c, std::ostream* os) { *os << Describe(c); }

class RaisedPlant : public ::testing::TestWithParam<BoxCase> {};

TEST_P(RaisedPlant, EveryPlantIsFoundAtItsHeight) {
  const BoxCase c = GetParam();
  const PlantedWalk w = testing::BoxStepWalk(c.height, c.brief_seconds, c.down_reach, c.swing_seconds);
  GaitOptions options;
  options.first_frame = 0;
  const GaitAnalysis g = AnalyzeGait(testing::SyntheticSkeleton(), testing::SyntheticRoles(), w.Positions(),
                                     w.FrameCount(), w.fps, options);
  for (int foot = 0; foot < 2; ++foot) {
    std::vector<const Plant*> designed;
    for (const Plant& p : w.plants)
      if (p.foot == foot) designed.push_back(&p);
    std::vector<const FootContact*> found;
    for (const FootContact& f : g.contacts)
      if (int(f.foot) == foot) found.push_back(&f);
    ASSERT_EQ(found.size(), designed.size()) << (foot ? "right" : "left") << " foot, " << Describe(c);
    for (size_t k = 0; k < found.size(); ++k) {
      SCOPED_TRACE(foot ? "right foot" : "left foot");
      // Heel strike within the hand labels' tolerance: the eased swing ends slow and low, so a few
      // frames before the designed landing already count as down.
      EXPECT_NEAR(found[k]->start_frame, designed[k]->start, 3) << "plant " << k << ", " << Describe(c);
      EXPECT_NEAR(found[k]->position.z(), designed[k]->ground.z(), 1e-9) << "plant " << k << ", " << Describe(c);
    }
  }
  // The right foot's steps: onto the block's face, up onto the block, down off it, on.
  std::vector<double> rises;
  for (const Step& s : g.steps)
    if (s.foot == Side::kRight) rises.push_back(s.rise_m);
  ASSERT_EQ(rises.size(), 4u) << Describe(c);
  EXPECT_NEAR(rises[1], c.height, 1e-9) << Describe(c);
  EXPECT_NEAR(rises[2], -c.height, 1e-9) << Describe(c);
  EXPECT_NEAR(rises[3], 0.0, 1e-9) << Describe(c);
}

// Blocks of 0.25-0.45 m, double stances of 0.2-0.3 s, stepping down ahead or nearly straight down
// (before the split of slow runs at two levels, the last four lost the plant on the block).
INSTANTIATE_TEST_SUITE_P(BoxSteps, RaisedPlant,
                         ::testing::Values(BoxCase{0.4, 0.25, 0.45, 0.45}, BoxCase{0.4, 0.2, 0.3, 0.45},
                                           BoxCase{0.4, 0.3, 0.15, 0.45}, BoxCase{0.4, 0.25, 0.08, 0.5},
                                           BoxCase{0.25, 0.2, 0.1, 0.4}, BoxCase{0.45, 0.25, 0.05, 0.5},
                                           BoxCase{0.4, 0.2, 0.0, 0.5}));

}  // namespace
}  // namespace walktune
