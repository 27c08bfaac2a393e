#pragma once

#include <string>
#include <vector>

namespace walktune {

// Editable, offline form of a gait library: tuned samples placed at 2D sites. A site is (step length,
// step height), both already divided by the subject's leg length so that samples of different
// subjects share one space. The values are any vector of fixed dimension (in walktune, the 194 walk
// parameters of the sample); the library does not interpret them.
struct RawGaitSample {
  int id = 0;                  // Caller's identifier, unique within the library, >= 0.
  double step_length = 0.0;    // Site x, leg lengths.
  double step_height = 0.0;    // Site y, leg lengths.
  std::vector<double> values;  // dimension values.
};

struct RawGaitLibrary {
  int dimension = 0;                 // Length of every sample's values.
  std::vector<RawGaitSample> samples;

  // Checks that there is at least one sample, ids are unique and non-negative, sites and values are
  // finite and every sample has `dimension` values. Returns true when valid; otherwise false with the
  // reason (naming the sample by position and id) in *why when why is not null.
  bool Validate(std::string* why = nullptr) const;
};

}  // namespace walktune
