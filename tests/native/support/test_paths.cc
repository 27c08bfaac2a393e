#include "test_paths.h"

#include <filesystem>

namespace walktune::testing {

std::string TestDataDir() { return WALKTUNE_TEST_DATA_DIR; }

std::string SharedMocapDir() {
  const std::filesystem::path dir(WALKTUNE_SHARED_MOCAP_DIR);
  std::error_code ec;
  if (std::filesystem::is_directory(dir, ec) &&
      std::filesystem::exists(dir / "cmu_07_01_walk.bvh", ec))
    return dir.string();
  return "";
}

std::string SharedClip(const std::string& file_name) {
  const std::string dir = SharedMocapDir();
  return dir.empty() ? "" : dir + "/" + file_name;
}

}  // namespace walktune::testing
