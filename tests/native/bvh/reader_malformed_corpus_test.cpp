// The malformed corpus: every file in tests/data/bvh/malformed is refused with one walktune::Error
// whose message is one line, names the file and the line listed in EXPECTED.tsv, and says what
// EXPECTED.tsv says it must.

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "bvh_test_util.h"
#include "test_paths.h"
#include "walktune/bvh/bvh_reader.h"

namespace walktune {
namespace {

struct MalformedCase {
  std::string file;
  int line = 0;
  std::string needle;
};

std::string CorpusDir() { return testing::TestDataDir() + "/bvh/malformed"; }

// Reads the manifest; a row that does not have three tab-separated fields becomes a case that fails
// with the manifest's own line, so a broken manifest cannot silently shrink the corpus.
std::vector<MalformedCase> LoadManifest() {
  std::vector<MalformedCase> cases;
  std::ifstream in(CorpusDir() + "/EXPECTED.tsv", std::ios::binary);
  std::string row;
  int number = 0;
  while (std::getline(in, row)) {
    ++number;
    if (!row.empty() && row.back() == '\r') row.pop_back();
    if (row.empty() || row[0] == '#') continue;
    const size_t a = row.find('\t');
    const size_t b = a == std::string::npos ? a : row.find('\t', a + 1);
    MalformedCase c;
    if (b == std::string::npos) {
      c.file = "EXPECTED.tsv row " + std::to_string(number) + " is malformed";
    } else {
      c.file = row.substr(0, a);
      c.line = std::atoi(row.substr(a + 1, b - a - 1).c_str());
      c.needle = row.substr(b + 1);
    }
    cases.push_back(c);
  }
  return cases;
}

class BvhMalformedCorpus : public ::testing::TestWithParam<MalformedCase> {};

TEST_P(BvhMalformedCorpus, IsRefusedWithTheExpectedMessage) {
  const MalformedCase& c = GetParam();
  ASSERT_GT(c.line, 0) << c.file;
  const std::string path = CorpusDir() + "/" + c.file;
  ASSERT_TRUE(std::filesystem::is_regular_file(path)) << path << " is listed but missing";
  try {
    const bvh::RawClip clip = bvh::ReadBvhFile(path);
    FAIL() << c.file << " was accepted (" << clip.joints.size() << " joints, " << clip.frame_count
           << " frames)";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << "message is not one line: " << what;
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), c.line) << what;
    EXPECT_EQ(what.rfind(path + ":" + std::to_string(c.line) + ": ", 0), 0u) << what;
    EXPECT_NE(what.find(c.needle), std::string::npos)
        << "message lacks \"" << c.needle << "\": " << what;
  }
  // Parsing the same bytes from memory gives the same line and message without a file name.
  try {
    bvh::ParseBvh(testing::ReadText(path));
    FAIL() << c.file << " was accepted from memory";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), "");
    EXPECT_EQ(e.line(), c.line);
    EXPECT_EQ(std::string(e.what()).rfind("line " + std::to_string(c.line) + ": ", 0), 0u) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Manifest, BvhMalformedCorpus, ::testing::ValuesIn(LoadManifest()),
                         [](const ::testing::TestParamInfo<MalformedCase>& info) {
                           std::string name;
                           for (const char ch : info.param.file)
                             name += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
                           return name;
                         });

TEST(BvhMalformedCorpusManifest, ListsEveryFileOnceAndHoldsAtLeastThirty) {
  const std::vector<MalformedCase> cases = LoadManifest();
  EXPECT_GE(cases.size(), 30u);
  std::set<std::string> listed;
  for (const MalformedCase& c : cases) EXPECT_TRUE(listed.insert(c.file).second) << c.file << " twice";
  for (const std::string& path : testing::ListFiles(CorpusDir(), ".bvh")) {
    const std::string name = std::filesystem::path(path).filename().string();
    EXPECT_EQ(listed.count(name), 1u) << name << " is in the corpus but not in EXPECTED.tsv";
  }
}

}  // namespace
}  // namespace walktune
