// Small hand-written files in tests/data/bvh/valid, each read with exact expectations.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "bvh_test_util.h"
#include "test_paths.h"
#include "walktune/bvh/bvh_reader.h"
#include "walktune/bvh/bvh_writer.h"

namespace walktune {
namespace {

using bvh::Channel;
using C = std::vector<Channel>;

std::string Fixture(const std::string& name) { return testing::TestDataDir() + "/bvh/valid/" + name; }

const C kZyx = {Channel::kZrotation, Channel::kYrotation, Channel::kXrotation};
const C kZxy = {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};
const C kRoot6 = {Channel::kXposition, Channel::kYposition, Channel::kZposition,
                  Channel::kZrotation, Channel::kYrotation, Channel::kXrotation};

TEST(BvhValidFixtures, ZxyOrderOnArms) {
  const bvh::RawClip c = bvh::ReadBvhFile(Fixture("zxy_arms.bvh"));
  ASSERT_EQ(c.joints.size(), 7u);
  const std::vector<std::string> names = {"Hips", "Chest", "LeftArm", "LeftForeArm", "RightArm",
                                          "RightForeArm", "Head"};
  const std::vector<int> parents = {-1, 0, 1, 2, 1, 4, 1};
  const std::vector<int> firsts = {0, 6, 9, 12, 15, 18, 21};
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(c.joints[i].name, names[i]);
    EXPECT_EQ(c.joints[i].parent, parents[i]) << names[i];
    EXPECT_EQ(c.joints[i].first_channel, firsts[i]) << names[i];
    EXPECT_EQ(c.FindJoint(names[i]), int(i));
  }
  EXPECT_EQ(c.FindJoint("Tail"), -1);
  EXPECT_EQ(c.joints[0].channels, kRoot6);
  EXPECT_EQ(c.joints[1].channels, kZyx);
  for (int i : {2, 3, 4, 5}) EXPECT_EQ(c.joints[size_t(i)].channels, kZxy) << names[size_t(i)];
  EXPECT_TRUE(c.joints[6].channels.empty());
  EXPECT_EQ(c.joints[0].offset, Eigen::Vector3d(0.5, 10, -2));
  EXPECT_EQ(c.joints[6].offset, Eigen::Vector3d(0, 2, 0.25));
  const std::vector<bool> end = {false, false, false, true, false, true, true};
  for (size_t i = 0; i < end.size(); ++i) EXPECT_EQ(c.joints[i].has_end_site, end[i]) << names[i];
  EXPECT_EQ(c.joints[3].end_site, Eigen::Vector3d(2.5, 0, 0));
  EXPECT_EQ(c.joints[5].end_site, Eigen::Vector3d(-2.5, 0, 0));
  EXPECT_EQ(c.joints[6].end_site, Eigen::Vector3d(0, 1.5, 0));
  EXPECT_EQ(c.channel_count, 21);
  EXPECT_EQ(c.frame_count, 3);
  EXPECT_EQ(c.frame_time, 0.0333333);
  ASSERT_EQ(c.values.size(), 63u);
  EXPECT_EQ(c.Value(0, 0), 0.5);
  EXPECT_EQ(c.Value(1, 2), -1.9);
  EXPECT_EQ(c.Value(1, 7), 2.5);
  EXPECT_EQ(c.Value(2, 9), 14);
  EXPECT_EQ(c.Value(2, 20), -35);
}

TEST(BvhValidFixtures, SixChannelsOnEveryJoint) {
  const bvh::RawClip c = bvh::ReadBvhFile(Fixture("six_channels_every_joint.bvh"));
  ASSERT_EQ(c.joints.size(), 3u);
  EXPECT_EQ(c.joints[0].channels,
            (C{Channel::kXposition, Channel::kYposition, Channel::kZposition, Channel::kXrotation,
               Channel::kYrotation, Channel::kZrotation}));
  EXPECT_EQ(c.joints[1].channels,
            (C{Channel::kZposition, Channel::kXposition, Channel::kYposition, Channel::kYrotation,
               Channel::kZrotation, Channel::kXrotation}));
  EXPECT_EQ(c.joints[2].channels,
            (C{Channel::kXrotation, Channel::kXposition, Channel::kYrotation, Channel::kYposition,
               Channel::kZrotation, Channel::kZposition}));
  EXPECT_EQ(c.joints[1].first_channel, 6);
  EXPECT_EQ(c.joints[2].first_channel, 12);
  EXPECT_EQ(c.channel_count, 18);
  EXPECT_EQ(c.frame_count, 2);
  EXPECT_EQ(c.frame_time, 0.04);
  for (int col = 0; col < 18; ++col) {
    EXPECT_EQ(c.Value(0, col), col + 1);
    EXPECT_EQ(c.Value(1, col), -(col + 1));
  }
  EXPECT_TRUE(c.joints[2].has_end_site);
  EXPECT_EQ(c.joints[2].end_site, Eigen::Vector3d(0, 0.5, 0));
}

TEST(BvhValidFixtures, PositionChannelsOnANonRootJoint) {
  const bvh::RawClip c = bvh::ReadBvhFile(Fixture("position_on_non_root.bvh"));
  ASSERT_EQ(c.joints.size(), 3u);
  EXPECT_EQ(c.joints[0].channels, kZxy);  // A root with rotations only.
  EXPECT_EQ(c.joints[1].channels,
            (C{Channel::kZrotation, Channel::kXposition, Channel::kYrotation, Channel::kYposition,
               Channel::kXrotation, Channel::kZposition}));
  EXPECT_EQ(c.joints[2].channels,
            (C{Channel::kXposition, Channel::kYposition, Channel::kZposition}));
  EXPECT_EQ(c.joints[2].first_channel, 9);
  EXPECT_EQ(c.joints[2].offset, Eigen::Vector3d(0, 0.4, 0));  // Kept; the channels override it later.
  EXPECT_EQ(c.channel_count, 12);
  EXPECT_EQ(c.frame_time, 0.008333333);
  EXPECT_EQ(c.Value(0, 10), 0.45);
  EXPECT_EQ(c.Value(1, 11), 0.01);
  EXPECT_EQ(c.Value(1, 0), -5);
}

TEST(BvhValidFixtures, CrlfTabsBlankLinesAndNumberForms) {
  const bvh::RawClip c = bvh::ReadBvhFile(Fixture("crlf_tabs_exponents.bvh"));
  ASSERT_EQ(c.joints.size(), 2u);
  EXPECT_EQ(c.joints[0].name, "Hips");  // Not "Hips\r": CR is whitespace.
  EXPECT_EQ(c.joints[0].offset, Eigen::Vector3d(1e-3, -25.0, 0.5));
  EXPECT_EQ(c.joints[1].offset, Eigen::Vector3d(0, -1, 2));
  EXPECT_EQ(c.joints[1].end_site, Eigen::Vector3d(0, -0.75, 0));
  EXPECT_EQ(c.frame_count, 3);
  EXPECT_EQ(c.frame_time, 0.0083333);
  const std::vector<double> row0 = {1e-3, -25.0, 0.5, -0.5, 1.5, 0, 100, 0.02, 0};
  for (int col = 0; col < 9; ++col) EXPECT_EQ(c.Value(0, col), row0[size_t(col)]) << col;
  EXPECT_TRUE(std::signbit(c.Value(0, 8)));  // "-0" keeps its sign.
  for (int col = 0; col < 9; ++col) EXPECT_EQ(c.Value(1, col), col + 2);
  EXPECT_EQ(c.Value(2, 0), -15.0);
  EXPECT_EQ(c.Value(2, 8), 8.25);
}

TEST(BvhValidFixtures, ZeroFramesIsAHierarchyWithoutMotion) {
  const bvh::RawClip c = bvh::ReadBvhFile(Fixture("zero_frames.bvh"));
  ASSERT_EQ(c.joints.size(), 1u);
  EXPECT_EQ(c.channel_count, 6);
  EXPECT_EQ(c.frame_count, 0);
  EXPECT_TRUE(c.values.empty());
  EXPECT_EQ(c.frame_time, 0.01);
  EXPECT_EQ(c.fps(), 100.0);
}

TEST(BvhValidFixtures, EveryFixtureRoundTripsExactly) {
  const auto files = testing::ListFiles(testing::TestDataDir() + "/bvh/valid", ".bvh");
  ASSERT_GE(files.size(), 5u);
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    const bvh::RawClip clip = bvh::ReadBvhFile(path);
    const std::string text = bvh::FormatBvh(clip);
    testing::ExpectSameClip(clip, bvh::ParseBvh(text), 0.0);
    // Formatting is a fixed point: the formatted text formats to itself.
    EXPECT_EQ(bvh::FormatBvh(bvh::ParseBvh(text)), text);
  }
}

}  // namespace
}  // namespace walktune
