#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "walktune/error.h"
#include "walktune/procedure/params.h"

namespace walktune {
namespace {

TEST(ParamTable, Has26KeyframeAnd168TimingParameters) {
  const auto& t = ParamTable();
  ASSERT_EQ(int(t.size()), kParamCount);
  EXPECT_EQ(kParamCount, 194);
  EXPECT_EQ(kKeyParamCount, 26);
  EXPECT_EQ(kTimingParamCount, 168);
  int key = 0, timing = 0;
  for (int i = 0; i < kParamCount; ++i) {
    if (t[size_t(i)].kind == ParamKind::kKeyframe) {
      ++key;
      EXPECT_LT(i, kKeyParamCount) << "keyframe parameters come first";
    } else {
      ++timing;
    }
  }
  EXPECT_EQ(key, 26);
  EXPECT_EQ(timing, 168);
}

TEST(ParamTable, NamesAreUniqueSnakeCaseAndFound) {
  std::set<std::string> names;
  for (int i = 0; i < kParamCount; ++i) {
    const ParamSpec& p = Param(i);
    const std::string name = p.name;
    EXPECT_TRUE(names.insert(name).second) << "duplicate name " << name;
    for (char c : name) EXPECT_TRUE((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_') << name;
    EXPECT_EQ(FindParam(name), i);
    EXPECT_FALSE(std::string(p.description).empty()) << name;
  }
  EXPECT_EQ(FindParam("no_such_parameter"), -1);
  EXPECT_EQ(std::string(Param(kStepLength).name), "step_length");
  EXPECT_EQ(std::string(Param(kStepHeight).name), "step_height");
  EXPECT_GE(FindParam("arm_swing"), 0);
}

TEST(ParamTable, DefaultsLieWithinBoundsThatAreOrdered) {
  for (const ParamSpec& p : ParamTable()) {
    EXPECT_LT(p.lower, p.upper) << p.name;
    EXPECT_GE(p.default_value, p.lower) << p.name;
    EXPECT_LE(p.default_value, p.upper) << p.name;
  }
  const std::vector<double> d = DefaultParams();
  EXPECT_EQ(CheckParams(d.data(), int(d.size())), "");
}

TEST(ParamTable, TimingRowsFollowTheDocumentedLayout) {
  for (int c = 0; c < kChannelCount; ++c)
    for (int i = 0; i < kIntervalCount; ++i)
      for (bool in : {false, true}) {
        const ParamSpec& p = Param(TimingParamIndex(c, i, in));
        EXPECT_EQ(p.kind, ParamKind::kTiming);
        EXPECT_EQ(p.unit, ParamUnit::kEase);
        EXPECT_EQ(p.channel, c);
        EXPECT_EQ(p.interval, i);
        EXPECT_EQ(p.ease_in, in);
        EXPECT_EQ(p.default_value, 0.0) << "default timings are linear (no velocity jump at keys)";
        EXPECT_NE(std::string(p.name).find(ChannelName(c)), std::string::npos);
      }
}

TEST(ParamTable, ScaleDependentParametersAreInLegLengths) {
  for (int k : {kStepLength, kStepHeight, kStepWidth, kPelvisDrop, kPelvisSway})
    EXPECT_EQ(Param(k).unit, ParamUnit::kLegLength) << Param(k).name;
}

TEST(ParamValidation, NamesTheOffendingParameter) {
  std::vector<double> p = DefaultParams();
  p[kStepHeight] = 10.0;
  try {
    ValidateParams(p.data(), int(p.size()), "walk.json");
    FAIL() << "out-of-bounds value accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("step_height"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("walk.json"), std::string::npos) << e.what();
  }
  p = DefaultParams();
  p[TimingParamIndex(kChFootLift, 2, true)] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(CheckParams(p.data(), int(p.size())).find("foot_lift_ease_in_left_passing"), std::string::npos);
  EXPECT_NE(CheckParams(p.data(), 193).find("194"), std::string::npos);
  EXPECT_THROW(Param(194), Error);
}

TEST(ParamInfluence, TimingTouchesItsIntervalAndTheMirroredOne) {
  const ParamInfluence a = Influence(TimingParamIndex(kChShoulderSwing, 1, false));
  EXPECT_EQ(a.channels, 1u << kChShoulderSwing);
  EXPECT_EQ(a.phase_intervals, (1u << 1) | (1u << 3));
  EXPECT_EQ(a.groups, uint32_t(kGroupLeftArm | kGroupRightArm));
  const ParamInfluence k = Influence(kStepLength);
  EXPECT_EQ(k.phase_intervals, 0xFu);
  EXPECT_TRUE(k.groups & kGroupRoot);
  for (int i = 0; i < kParamCount; ++i) {
    const ParamInfluence inf = Influence(i);
    EXPECT_NE(inf.channels, 0u) << Param(i).name << " drives no channel";
    EXPECT_NE(inf.groups, 0u) << Param(i).name;
  }
}

TEST(ParamInfluence, IntervalFramesPartitionACycle) {
  for (int K : {4, 7, 30, 61, 120}) {
    int next = 0;
    for (int i = 0; i < kIntervalCount; ++i) {
      int first = 0, end = 0;
      IntervalFrames(i, K, &first, &end);
      EXPECT_EQ(first, next);
      for (int f = first; f < end; ++f) EXPECT_EQ(FrameInterval(f, K), i) << "K=" << K << " f=" << f;
      next = end;
    }
    EXPECT_EQ(next, K);
    EXPECT_EQ(FrameInterval(K + 1, K), FrameInterval(1, K));
  }
}

}  // namespace
}  // namespace walktune
