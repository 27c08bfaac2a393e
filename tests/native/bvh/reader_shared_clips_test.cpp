// Every CMU clip of the shared folder parses with the layout SOURCES.md describes, and survives a
// write and a read unchanged.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "bvh_test_util.h"
#include "test_paths.h"
#include "walktune/bvh/bvh_reader.h"
#include "walktune/bvh/bvh_writer.h"

namespace walktune {
namespace {

using testing::ListFiles;
using testing::ReadText;

// Counts motion rows independently of the reader: non-blank lines after the "Frame Time:" line.
int CountRows(const std::string& text) {
  const size_t at = text.find("Frame Time:");
  if (at == std::string::npos) return -1;
  size_t p = text.find('\n', at);
  int rows = 0;
  while (p != std::string::npos && p + 1 < text.size()) {
    const size_t next = text.find('\n', p + 1);
    const std::string line = text.substr(p + 1, (next == std::string::npos ? text.size() : next) - p - 1);
    if (line.find_first_not_of(" \t\r") != std::string::npos) ++rows;
    p = next;
  }
  return rows;
}

std::vector<std::string> SharedClips() {
  const std::string dir = testing::SharedMocapDir();
  return dir.empty() ? std::vector<std::string>{} : ListFiles(dir, ".bvh");
}

TEST(BvhSharedClips, EveryClipParsesWithTheCgspeedLayout) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  const auto clips = SharedClips();
  ASSERT_FALSE(clips.empty());
  for (const std::string& path : clips) {
    SCOPED_TRACE(path);
    const bvh::RawClip clip = bvh::ReadBvhFile(path);
    EXPECT_EQ(clip.source, path);
    EXPECT_EQ(clip.joints.size(), 31u);
    EXPECT_EQ(clip.channel_count, 96);
    EXPECT_EQ(clip.frame_count, CountRows(ReadText(path)));
    EXPECT_GT(clip.frame_count, 100);
    EXPECT_EQ(clip.values.size(), size_t(clip.frame_count) * 96);
    // 120 fps, except the two subject-143 clips at 60 fps (SOURCES.md).
    EXPECT_TRUE(clip.frame_time == 0.0083333 || clip.frame_time == 0.0166667) << clip.frame_time;
    // cgspeed layout: a six-channel root, then Z Y X rotations everywhere, seven End Sites.
    EXPECT_EQ(clip.joints[0].name, "Hips");
    EXPECT_EQ(clip.joints[0].parent, -1);
    ASSERT_EQ(clip.joints[0].channels.size(), 6u);
    EXPECT_EQ(clip.joints[0].channels[0], bvh::Channel::kXposition);
    int end_sites = 0;
    for (size_t i = 1; i < clip.joints.size(); ++i) {
      const bvh::RawJoint& j = clip.joints[i];
      EXPECT_LT(j.parent, int(i));
      EXPECT_GE(j.parent, 0);
      const std::vector<bvh::Channel> zyx = {bvh::Channel::kZrotation, bvh::Channel::kYrotation,
                                             bvh::Channel::kXrotation};
      EXPECT_EQ(j.channels, zyx) << j.name;
      EXPECT_EQ(j.first_channel, 6 + 3 * int(i - 1));
      end_sites += j.has_end_site;
    }
    EXPECT_EQ(end_sites, 7);
    EXPECT_GE(clip.FindJoint("LeftFoot"), 0);
    EXPECT_GE(clip.FindJoint("RightHand"), 0);
  }
}

TEST(BvhSharedClips, FirstRowOfAKnownClipIsReadExactly) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  const bvh::RawClip clip = bvh::ReadBvhFile(testing::SharedClip("cmu_03_04_walk_uneven_terrain.bvh"));
  ASSERT_EQ(clip.frame_count, 4723);
  // The values of the first motion row as printed in the file.
  EXPECT_EQ(clip.Value(0, 0), -5.7489);
  EXPECT_EQ(clip.Value(0, 1), 19.4479);
  EXPECT_EQ(clip.Value(0, 2), -24.4488);
  EXPECT_EQ(clip.Value(0, 9), -21.0);
  EXPECT_EQ(clip.joints[2].name, "LeftUpLeg");
  EXPECT_EQ(clip.joints[2].offset, Eigen::Vector3d(1.67711, -1.75950, 0.70433));
  EXPECT_EQ(clip.joints[5].end_site, Eigen::Vector3d(-0.00112, -0.00292, 0.95564));
}

TEST(BvhSharedClips, EveryClipRoundTripsExactlyThroughFormatAndFile) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  const std::filesystem::path dir = testing::MakeTempDir("walktune_bvh_rt_");
  for (const std::string& path : SharedClips()) {
    SCOPED_TRACE(path);
    const bvh::RawClip clip = bvh::ReadBvhFile(path);
    const bvh::RawClip again = bvh::ParseBvh(bvh::FormatBvh(clip), "formatted");
    testing::ExpectSameClip(clip, again, 0.0);
    const std::string out = (dir / std::filesystem::path(path).filename()).string();
    bvh::WriteBvhFile(clip, out);
    testing::ExpectSameClip(clip, bvh::ReadBvhFile(out), 0.0);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace walktune
