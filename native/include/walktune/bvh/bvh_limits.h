#pragma once

namespace walktune::bvh {

// Limits past which the reader calls a file absurd rather than trying to hold it. They are far above
// any real capture (a day of motion at 120 fps is about 10 million frames; a detailed hand-and-face rig
// has a few hundred joints) and keep a corrupt or hostile header from asking for gigabytes.
constexpr long long kMaxBvhFrames = 10'000'000;
constexpr int kMaxBvhJoints = 10'000;
constexpr long long kMaxBvhFileBytes = 1LL << 30;

}  // namespace walktune::bvh
