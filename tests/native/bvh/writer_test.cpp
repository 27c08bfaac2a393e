// FormatBvh and WriteBvhFile: the text they write, the files they leave, and the clips they refuse.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "bvh_test_util.h"
#include "walktune/bvh/bvh_reader.h"
#include "walktune/bvh/bvh_writer.h"
#include "walktune/bvh/raw_clip_validate.h"

namespace walktune {
namespace {

using bvh::Channel;
namespace fs = std::filesystem;

// Root with a child chain and a sibling: exercises closing several braces at once.
bvh::RawClip SmallClip() {
  bvh::RawClip c;
  c.source = "small";
  auto add = [&](const std::string& name, int parent, std::vector<Channel> channels) {
    bvh::RawJoint j;
    j.name = name;
    j.parent = parent;
    j.offset = Eigen::Vector3d(0.1 * double(c.joints.size()), 1.0 / 3.0, -2e-7);
    j.channels = std::move(channels);
    j.first_channel = c.channel_count;
    c.channel_count += int(j.channels.size());
    c.joints.push_back(j);
  };
  add("Root", -1, {Channel::kXposition, Channel::kYposition, Channel::kZposition, Channel::kZrotation,
                   Channel::kXrotation, Channel::kYrotation});
  add("A", 0, {Channel::kZrotation, Channel::kYrotation, Channel::kXrotation});
  add("A2", 1, {Channel::kYposition});
  add("B", 0, {});
  c.joints[2].has_end_site = true;
  c.joints[2].end_site = Eigen::Vector3d(0, 1e-300, 1e300);
  c.joints[3].has_end_site = true;
  c.frame_count = 3;
  c.frame_time = 1.0 / 120.0;
  for (int i = 0; i < c.frame_count * c.channel_count; ++i) c.values.push_back(std::sin(i) * 1e3 / 7.0);
  return c;
}

TEST(BvhWriter, FormatsNestedJointsAndReadsBackBitForBit) {
  const bvh::RawClip clip = SmallClip();
  const std::string text = bvh::FormatBvh(clip);
  EXPECT_EQ(text.rfind("HIERARCHY\nROOT Root\n{\n\tOFFSET 0 0.3333333333333333 -2e-07\n"
                       "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                       "\tJOINT A\n", 0), 0u) << text;
  EXPECT_NE(text.find("\t\t\tEnd Site\n\t\t\t{\n\t\t\t\tOFFSET 0 1e-300 1e+300\n\t\t\t}\n\t\t}\n\t}\n"
                      "\tJOINT B\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\tJOINT B\n\t{\n\t\tOFFSET 0.30000000000000004 0.3333333333333333 -2e-07\n"
                      "\t\tCHANNELS 0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("}\nMOTION\nFrames: 3\nFrame Time: 0.008333333333333333\n"), std::string::npos);
  testing::ExpectSameClip(clip, bvh::ParseBvh(text), 0.0);
}

TEST(BvhWriter, WritesAtomicallyAndReplacesAnExistingFile) {
  const fs::path dir = testing::MakeTempDir("walktune_bvh_w_");
  const std::string path = (dir / "out.bvh").string();
  {
    std::ofstream old(path);
    old << "old contents";
  }
  const bvh::RawClip clip = SmallClip();
  bvh::WriteBvhFile(clip, path);
  testing::ExpectSameClip(clip, bvh::ReadBvhFile(path), 0.0);
  EXPECT_EQ(testing::ReadText(path), bvh::FormatBvh(clip));
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) entries += (void(e), 1);
  EXPECT_EQ(entries, 1) << "a temporary file was left behind";
  fs::remove_all(dir);
}

TEST(BvhWriter, FailsWithThePathAndLeavesNothingWhenTheFolderIsMissing) {
  const fs::path dir = testing::MakeTempDir("walktune_bvh_w_");
  const std::string path = (dir / "missing" / "out.bvh").string();
  try {
    bvh::WriteBvhFile(SmallClip(), path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), path);
  }
  EXPECT_TRUE(fs::is_empty(dir));
  EXPECT_THROW(bvh::WriteBvhFile(SmallClip(), dir.string()), Error);  // A folder is not a file.
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(BvhWriter, InvalidClipWritesNoFile) {
  const fs::path dir = testing::MakeTempDir("walktune_bvh_w_");
  bvh::RawClip clip = SmallClip();
  clip.values.pop_back();
  EXPECT_THROW(bvh::WriteBvhFile(clip, (dir / "out.bvh").string()), Error);
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

// Each edit breaks one rule of ValidateRawClip; the message must name what is wrong.
TEST(BvhValidateRawClip, RefusesEachKindOfInvalidClip) {
  EXPECT_NO_THROW(bvh::ValidateRawClip(SmallClip()));
  struct Case {
    const char* needle;
    void (*edit)(bvh::RawClip&);
  };
  const Case cases[] = {
      {"no joints", [](bvh::RawClip& c) { c.joints.clear(); }},
      {"must be the root", [](bvh::RawClip& c) { c.joints[0].parent = 2; }},
      {"second root", [](bvh::RawClip& c) { c.joints[3].parent = -1; }},
      {"must come before its child", [](bvh::RawClip& c) { c.joints[1].parent = 3; }},
      {"not in depth-first order", [](bvh::RawClip& c) { c.joints[3].parent = 1; c.joints[2].parent = 0; c.joints[3].parent = 1; }},
      {"whitespace", [](bvh::RawClip& c) { c.joints[1].name = "Left Arm"; }},
      {"empty", [](bvh::RawClip& c) { c.joints[1].name = ""; }},
      {"repeats a joint name", [](bvh::RawClip& c) { c.joints[3].name = "A"; }},
      {"non-finite offset", [](bvh::RawClip& c) { c.joints[1].offset.x() = NAN; }},
      {"non-finite End Site", [](bvh::RawClip& c) { c.joints[2].end_site.y() = INFINITY; }},
      {"lists a channel twice", [](bvh::RawClip& c) { c.joints[1].channels[2] = Channel::kZrotation; }},
      {"first_channel", [](bvh::RawClip& c) { c.joints[2].first_channel = 8; }},
      {"channel_count", [](bvh::RawClip& c) { c.channel_count = 11; }},
      {"frame_time", [](bvh::RawClip& c) { c.frame_time = 0; }},
      {"frame_time", [](bvh::RawClip& c) { c.frame_time = NAN; }},
      {"frame_count", [](bvh::RawClip& c) { c.frame_count = -1; }},
      {"values holds", [](bvh::RawClip& c) { c.values.push_back(0); }},
      {"non-finite value at frame 1, column 3", [](bvh::RawClip& c) { c.values[10 + 3] = NAN; }},
  };
  for (const Case& k : cases) {
    bvh::RawClip clip = SmallClip();
    k.edit(clip);
    try {
      bvh::ValidateRawClip(clip);
      ADD_FAILURE() << "accepted a clip that should fail with: " << k.needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(k.needle), std::string::npos) << e.what();
      EXPECT_EQ(e.file(), "small");
    }
    EXPECT_THROW(bvh::FormatBvh(clip), Error) << k.needle;
  }
}

}  // namespace
}  // namespace walktune
