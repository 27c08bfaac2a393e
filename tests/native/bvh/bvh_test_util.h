#pragma once

// Helpers shared by the BVH tests: file access and a clip comparison that says which field differs.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "walktune/bvh/raw_clip.h"

namespace walktune::testing {

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Files in `dir` whose name ends with `suffix`, sorted so that test order is stable.
inline std::vector<std::string> ListFiles(const std::string& dir, const std::string& suffix) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
      out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// A fresh empty folder under the system temp folder; the caller removes it.
inline std::filesystem::path MakeTempDir(const std::string& prefix) {
  std::random_device rd;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (prefix + std::to_string(rd()) + std::to_string(rd()));
  std::filesystem::create_directories(dir);
  return dir;
}

// True when a and b agree to `rel` relative to the larger magnitude (absolute near zero).
inline bool Near(double a, double b, double rel) {
  return std::fabs(a - b) <= rel * std::max({1.0, std::fabs(a), std::fabs(b)});
}

// Compares everything a BVH file holds; `rel` = 0 demands bit-identical numbers.
inline void ExpectSameClip(const bvh::RawClip& a, const bvh::RawClip& b, double rel) {
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (size_t i = 0; i < a.joints.size(); ++i) {
    const bvh::RawJoint& x = a.joints[i];
    const bvh::RawJoint& y = b.joints[i];
    SCOPED_TRACE("joint " + std::to_string(i) + " " + x.name);
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.parent, y.parent);
    EXPECT_EQ(x.channels, y.channels);
    EXPECT_EQ(x.first_channel, y.first_channel);
    EXPECT_EQ(x.has_end_site, y.has_end_site);
    for (int k = 0; k < 3; ++k) {
      EXPECT_TRUE(Near(x.offset[k], y.offset[k], rel)) << x.offset[k] << " vs " << y.offset[k];
      EXPECT_TRUE(Near(x.end_site[k], y.end_site[k], rel)) << x.end_site[k] << " vs " << y.end_site[k];
    }
  }
  EXPECT_EQ(a.channel_count, b.channel_count);
  EXPECT_EQ(a.frame_count, b.frame_count);
  EXPECT_TRUE(Near(a.frame_time, b.frame_time, rel)) << a.frame_time << " vs " << b.frame_time;
  ASSERT_EQ(a.values.size(), b.values.size());
  size_t bad = 0;
  for (size_t k = 0; k < a.values.size(); ++k)
    if (!Near(a.values[k], b.values[k], rel) && bad++ < 5)
      ADD_FAILURE() << "value " << k << ": " << a.values[k] << " vs " << b.values[k];
  EXPECT_EQ(bad, 0u);
}

}  // namespace walktune::testing
