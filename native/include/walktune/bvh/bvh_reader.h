#pragma once

#include <string>
#include <string_view>

#include "walktune/bvh/raw_clip.h"
#include "walktune/error.h"

namespace walktune::bvh {

// Parses BVH text. `source` names the text in error messages. Throws walktune::Error (with the file
// and the 1-based line of the problem) on any malformed input; never returns a partial clip.
RawClip ParseBvh(std::string_view text, const std::string& source = "");

// Reads and parses a BVH file; errors name the path.
RawClip ReadBvhFile(const std::string& path);

}  // namespace walktune::bvh
