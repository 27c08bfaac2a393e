// Detected heel strikes against hand labels (tests/data/gait/<clip>.contacts.tsv; see the comment
// at the top of each file for how they were made).

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "clip_fixture.h"
#include "walktune/error.h"
#include "walktune/gait/gait_analysis.h"

namespace walktune {
namespace {

struct Label {
  Side foot = Side::kLeft;
  int frame = 0, earliest = 0, latest = 0;
  std::string note;
  int line = 0;
};

// Reads foot<TAB>frame<TAB>earliest<TAB>latest<TAB>note rows; '#' lines are comments.
std::vector<Label> ReadLabels(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path, 0, "cannot open the label file");
  std::vector<Label> out;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    if (text.empty() || text[0] == '#') continue;
    std::istringstream row(text);
    std::string foot;
    Label l;
    l.line = line;
    if (!(row >> foot >> l.frame >> l.earliest >> l.latest))
      throw Error(path, line, "expected: foot frame earliest latest [note]");
    if (foot != "L" && foot != "R") throw Error(path, line, "foot must be L or R, got '" + foot + "'");
    if (!(l.earliest <= l.frame && l.frame <= l.latest))
      throw Error(path, line, "earliest <= frame <= latest does not hold");
    l.foot = foot == "L" ? Side::kLeft : Side::kRight;
    std::getline(row >> std::ws, l.note);
    out.push_back(l);
  }
  return out;
}

class GaitLabels : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { WALKTUNE_REQUIRE_SHARED_MOCAP(); }
};

TEST_P(GaitLabels, ContactStartsMatchHandLabelsWithinThreeFrames) {
  const std::string clip = GetParam();
  const std::string path =
      testing::TestDataDir() + "/gait/" + clip.substr(0, clip.size() - 4) + ".contacts.tsv";
  const std::vector<Label> labels = ReadLabels(path);
  ASSERT_FALSE(labels.empty());
  const testing::LoadedClip c = testing::LoadSharedClip(clip);
  const GaitAnalysis g = AnalyzeGait(c.clip.skeleton, c.roles, c.positions, c.frames, c.fps);

  // One to one, in order per foot: no misses, no extras.
  for (Side side : {Side::kLeft, Side::kRight}) {
    std::vector<const Label*> want;
    std::vector<const FootContact*> got;
    for (const Label& l : labels)
      if (l.foot == side) want.push_back(&l);
    for (const FootContact& f : g.contacts)
      if (f.foot == side) got.push_back(&f);
    EXPECT_EQ(got.size(), want.size()) << SideName(side) << " foot of " << clip;
    const size_t n = std::min(got.size(), want.size());
    int worst = 0;
    for (size_t k = 0; k < n; ++k) {
      const Label& l = *want[k];
      const int s = got[k]->start_frame;
      EXPECT_GE(s, l.earliest - 3) << path << ":" << l.line << " " << SideName(side) << " labelled "
                                   << l.frame << ", detected " << s;
      EXPECT_LE(s, l.latest + 3) << path << ":" << l.line << " " << SideName(side) << " labelled "
                                 << l.frame << ", detected " << s;
      if (l.earliest == l.latest) worst = std::max(worst, std::abs(s - l.frame));
    }
    std::printf("  %s %s: %zu labels, %zu detected, worst |detected - label| %d frames (rows "
                "without a window)\n",
                clip.c_str(), SideName(side), want.size(), got.size(), worst);
  }
}

INSTANTIATE_TEST_SUITE_P(Labelled, GaitLabels,
                         ::testing::Values("cmu_07_01_walk.bvh", "cmu_02_01_walk.bvh",
                                           "cmu_03_03_walk_uneven_terrain.bvh"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string n = info.param.substr(0, info.param.size() - 4);
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

}  // namespace
}  // namespace walktune
