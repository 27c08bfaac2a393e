#include "walktune/library/raw_gait_library.h"

#include <cmath>
#include <unordered_map>

namespace walktune {

namespace {

bool Fail(std::string* why, std::string message) {
  if (why) *why = std::move(message);
  return false;
}

std::string SampleName(size_t index, int id) {
  return "sample " + std::to_string(index) + " (id " + std::to_string(id) + ")";
}

}  // namespace

bool RawGaitLibrary::Validate(std::string* why) const {
  if (dimension < 0) return Fail(why, "gait library dimension is negative");
  if (samples.empty()) return Fail(why, "gait library has no samples");
  std::unordered_map<int, size_t> seen;
  seen.reserve(samples.size());
  for (size_t i = 0; i < samples.size(); ++i) {
    const RawGaitSample& s = samples[i];
    if (s.id < 0) return Fail(why, SampleName(i, s.id) + ": id must be >= 0");
    auto inserted = seen.emplace(s.id, i);
    if (!inserted.second) {
      return Fail(why, SampleName(i, s.id) + ": id already used by sample " +
                           std::to_string(inserted.first->second));
    }
    if (!std::isfinite(s.step_length)) return Fail(why, SampleName(i, s.id) + ": step length is not finite");
    if (!std::isfinite(s.step_height)) return Fail(why, SampleName(i, s.id) + ": step height is not finite");
    if (int(s.values.size()) != dimension) {
      return Fail(why, SampleName(i, s.id) + ": has " + std::to_string(s.values.size()) +
                           " values, the library's dimension is " + std::to_string(dimension));
    }
    for (size_t k = 0; k < s.values.size(); ++k) {
      if (!std::isfinite(s.values[k])) {
        return Fail(why, SampleName(i, s.id) + ": value " + std::to_string(k) + " is not finite");
      }
    }
  }
  return true;
}

}  // namespace walktune
