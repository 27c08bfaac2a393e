// ParseBvh on in-memory text: the forms the fixtures do not cover, and the guarantees about errors.

#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "bvh_test_util.h"
#include "walktune/bvh/bvh_reader.h"

namespace walktune {
namespace {

using bvh::Channel;

std::string OneJoint(const std::string& channels, const std::string& rows, int frames) {
  return "HIERARCHY\nROOT A\n{\n OFFSET 1 2 3\n CHANNELS " + channels + "\n}\nMOTION\nFrames: " +
         std::to_string(frames) + "\nFrame Time: 0.5\n" + rows;
}

// Returns the error a text raises, failing the test if it is accepted.
Error ErrorOf(const std::string& text) {
  try {
    bvh::ParseBvh(text, "mem.bvh");
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return Error("accepted");
}

TEST(BvhReaderText, KeepsTheSourceNameAndPrefixesLinesWithoutOne) {
  EXPECT_EQ(bvh::ParseBvh(OneJoint("0", "", 0), "x.bvh").source, "x.bvh");
  try {
    bvh::ParseBvh("HIERARCHY\nJOINT A\n");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "line 2: expected ROOT after HIERARCHY, found 'JOINT'");
  }
}

TEST(BvhReaderText, AcceptsAnyChannelCountFromZeroToSix) {
  const bvh::RawClip c = bvh::ParseBvh(OneJoint("1 Yrotation", "7\n-8\n", 2));
  EXPECT_EQ(c.joints[0].channels, std::vector<Channel>{Channel::kYrotation});
  EXPECT_EQ(c.values, (std::vector<double>{7, -8}));
  const bvh::RawClip five = bvh::ParseBvh(
      OneJoint("5 Xposition Zposition Xrotation Yrotation Zrotation", "1 2 3 4 5\n", 1));
  EXPECT_EQ(five.channel_count, 5);
}

TEST(BvhReaderText, MatchesChannelNamesAndKeywordsWithoutRegardToCase) {
  const bvh::RawClip c = bvh::ParseBvh(
      "hierarchy\nroot A\n{\n offset 0 0 0\n channels 3 XROTATION yRotation zrotation\n end site\n"
      " {\n  offset 0 1 0\n }\n}\nmotion\nframes: 1\nframe time: 0.1\n1 2 3\n");
  EXPECT_EQ(c.joints[0].channels,
            (std::vector<Channel>{Channel::kXrotation, Channel::kYrotation, Channel::kZrotation}));
  EXPECT_TRUE(c.joints[0].has_end_site);
}

TEST(BvhReaderText, ReadsBracesGluedToWordsAndAByteOrderMark) {
  const bvh::RawClip c = bvh::ParseBvh(
      "\xef\xbb\xbfHIERARCHY\nROOT A{\n OFFSET 0 0 0\n CHANNELS 0\n JOINT B{ OFFSET 1 0 0 CHANNELS 0 "
      "End Site{ OFFSET 0 0 1 }}\n}\nMOTION\nFrames: 0\nFrame Time: 1\n");
  ASSERT_EQ(c.joints.size(), 2u);
  EXPECT_EQ(c.joints[1].name, "B");
  EXPECT_EQ(c.joints[1].parent, 0);
  EXPECT_EQ(c.joints[1].end_site, Eigen::Vector3d(0, 0, 1));
}

TEST(BvhReaderText, TakesKeywordLookalikesAsJointNames) {
  const bvh::RawClip c = bvh::ParseBvh(
      "HIERARCHY\nROOT Root\n{\n OFFSET 0 0 0\n CHANNELS 0\n JOINT End\n {\n  OFFSET 0 1 0\n"
      "  CHANNELS 0\n  End Site\n  {\n   OFFSET 0 1 0\n  }\n }\n}\nMOTION\nFrames: 0\nFrame Time: 1\n");
  ASSERT_EQ(c.joints.size(), 2u);
  EXPECT_EQ(c.joints[0].name, "Root");
  EXPECT_EQ(c.joints[1].name, "End");
  EXPECT_TRUE(c.joints[1].has_end_site);
}

TEST(BvhReaderText, ReadsALastRowWithoutANewline) {
  const bvh::RawClip c = bvh::ParseBvh(OneJoint("2 Xrotation Yrotation", "1 2\n3 4", 2));
  EXPECT_EQ(c.values, (std::vector<double>{1, 2, 3, 4}));
}

TEST(BvhReaderText, NamesTheJointInHierarchyErrors) {
  const Error e = ErrorOf(
      "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 0\n JOINT B\n {\n  OFFSET 0 0 0\n"
      "  CHANNELS 1 Qrotation\n }\n}\n");
  EXPECT_EQ(e.file(), "mem.bvh");
  EXPECT_EQ(e.line(), 9);
  EXPECT_NE(e.message().find("joint 'B'"), std::string::npos) << e.what();
}

TEST(BvhReaderText, QuotesControlAndNonAsciiBytesInMessages) {
  const Error e = ErrorOf(OneJoint("1 Xrotation", "1\xc3\xa9\n", 1));
  EXPECT_NE(std::string(e.what()).find("'1\\xc3\\xa9'"), std::string::npos) << e.what();
  const Error long_token = ErrorOf(OneJoint("1 Xrotation", std::string(5000, 'x') + "\n", 1));
  EXPECT_LT(std::string(long_token.what()).size(), 200u);
}

TEST(BvhReaderText, RejectsAnOffsetOfFourNumbers) {
  const Error e = ErrorOf("HIERARCHY\nROOT A\n{\n OFFSET 0 0 0 0\n CHANNELS 0\n}\n");
  EXPECT_EQ(e.line(), 4);
  EXPECT_NE(e.message().find("unexpected '0' in joint 'A'"), std::string::npos) << e.what();
}

TEST(BvhReaderText, RejectsChannelsOnAClipWithNoChannelsButRows) {
  const Error e = ErrorOf(OneJoint("0", "1\n", 1));
  EXPECT_NE(e.message().find("too many values in frame 0 (0-based): expected 0, found 1"),
            std::string::npos) << e.what();
}

// Inputs built to be slow for a careless parser: thousands of nested joints (recursion depth),
// a huge claimed frame count (allocation), a very long line of values (quadratic scanning). Each must
// end in an Error quickly; the time bound is loose so that it only catches pathological behaviour.
TEST(BvhReaderText, HostileInputsFailFastWithoutDeepRecursionOrHugeAllocation) {
  std::string deep = "HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  for (int i = 1; i < 9000; ++i) deep += "JOINT J" + std::to_string(i) + "\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  const std::string long_row(4 << 20, '1');
  const std::string cases[] = {
      deep,
      OneJoint("1 Xrotation", "1\n", 9999999),
      OneJoint("1 Xrotation", long_row + " " + long_row + "\n", 1),
  };
  for (const std::string& text : cases) {
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_THROW(bvh::ParseBvh(text), Error);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(seconds, 2.0);
  }
  const Error e = ErrorOf(deep);
  EXPECT_NE(e.message().find("9000 '{' not closed"), std::string::npos) << e.what();
}

TEST(BvhReaderText, ReadBvhFileNamesThePathWhenItCannotRead) {
  try {
    bvh::ReadBvhFile("no/such/folder/clip.bvh");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), "no/such/folder/clip.bvh");
    EXPECT_NE(e.message().find("cannot open"), std::string::npos) << e.what();
  }
  const auto dir = testing::MakeTempDir("walktune_bvh_dir_");
  EXPECT_THROW(bvh::ReadBvhFile(dir.string()), Error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace walktune
