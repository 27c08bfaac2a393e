#pragma once

#include <string>

#include "walktune/bvh/raw_clip.h"

namespace walktune::bvh {

// Formats a clip as BVH text that ParseBvh reads back to the same clip (values to 1e-6 relative).
std::string FormatBvh(const RawClip& clip);

// Writes atomically: to a temporary file beside `path`, then renamed over it.
void WriteBvhFile(const RawClip& clip, const std::string& path);

}  // namespace walktune::bvh
