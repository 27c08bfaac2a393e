#pragma once

#include <string>

namespace walktune::testing {

// Folder of the project's own small fixtures (always present).
std::string TestDataDir();

// Folder of the shared CMU clips, or "" when it is absent (users' clones do not have it).
// Tests that need it call GTEST_SKIP() with a message saying so.
std::string SharedMocapDir();

// Full path of a shared clip, or "" when the shared folder is absent.
std::string SharedClip(const std::string& file_name);

}  // namespace walktune::testing

// Skips the current test with a clear message when the shared clips are not present.
#define WALKTUNE_REQUIRE_SHARED_MOCAP()                                                   \
  do {                                                                                    \
    if (::walktune::testing::SharedMocapDir().empty())                                    \
      GTEST_SKIP() << "shared MoCap folder not found (expected ../shared/mocap beside "   \
                      "the checkout); skipping a test that needs the CMU clips";          \
  } while (0)
