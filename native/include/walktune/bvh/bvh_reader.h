#pragma once

#include <string>
#include <string_view>

#include "walktune/bvh/bvh_limits.h"
#include "walktune/bvh/raw_clip.h"
#include "walktune/error.h"

namespace walktune::bvh {

// The dialect read (decisions the BVH "spec" leaves open, taken to accept what exporters write and
// refuse what is ambiguous):
// - Tokens are separated by spaces, tabs, CR and LF; '{' and '}' are tokens even when glued to a word.
//   A UTF-8 byte order mark at the start is skipped. Keywords and channel names match without regard
//   to case ("Xrotation", "XROTATION"); joint names are single tokens, compared exactly, and must be
//   unique. A name that looks like a keyword ("Root", "End") is still a name.
// - One ROOT. Every joint has one OFFSET and one CHANNELS line, the CHANNELS before its child joints
//   (motion columns follow joint order); CHANNELS lists 0 to 6 distinct names, positions and
//   rotations in any mix and order.
//   A joint may hold at most one End Site (an OFFSET and nothing else).
// - MOTION, "Frames: N" (0 <= N <= kMaxBvhFrames) and "Frame Time: T" (finite, > 0) come next; the
//   rows follow, one frame a line, blank lines ignored, exactly channel_count numbers each, all finite.
//   Numbers are decimal as strtod reads them in the C locale (exponents, a leading '.', a leading '+'),
//   never hex. The number of rows must equal N.
// - Error lines are 1-based file lines; at the end of the text, the line of the last token. Frames in
//   messages are 0-based, like RawClip::Value.
// Time and memory are linear in the text size; the hierarchy is parsed without recursion.

// Parses BVH text. `source` names the text in error messages. Throws walktune::Error (with the file
// and the 1-based line of the problem) on any malformed input; never returns a partial clip.
RawClip ParseBvh(std::string_view text, const std::string& source = "");

// Reads and parses a BVH file; errors name the path.
RawClip ReadBvhFile(const std::string& path);

}  // namespace walktune::bvh
