// libFuzzer target for the BVH reader. Any input may be refused with walktune::Error; anything else
// escaping (another exception, a sanitizer report, a crash) is a bug. An accepted input must also
// format and read back to the same clip, bit for bit, which checks the reader's output invariants and
// the writer at once.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "walktune/bvh/bvh_reader.h"
#include "walktune/bvh/bvh_writer.h"
#include "walktune/error.h"

namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool SameClip(const walktune::bvh::RawClip& a, const walktune::bvh::RawClip& b) {
  if (a.joints.size() != b.joints.size() || a.frame_count != b.frame_count ||
      a.channel_count != b.channel_count || !SameBits(a.frame_time, b.frame_time) ||
      a.values.size() != b.values.size())
    return false;
  for (size_t i = 0; i < a.joints.size(); ++i) {
    const auto& x = a.joints[i];
    const auto& y = b.joints[i];
    if (x.name != y.name || x.parent != y.parent || x.channels != y.channels ||
        x.first_channel != y.first_channel || x.has_end_site != y.has_end_site)
      return false;
    for (int k = 0; k < 3; ++k)
      if (!SameBits(x.offset[k], y.offset[k]) || !SameBits(x.end_site[k], y.end_site[k])) return false;
  }
  for (size_t k = 0; k < a.values.size(); ++k)
    if (!SameBits(a.values[k], b.values[k])) return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  walktune::bvh::RawClip clip;
  try {
    clip = walktune::bvh::ParseBvh(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz");
  } catch (const walktune::Error&) {
    return 0;
  }
  // Outside the try: an Error here means the reader accepted something the writer refuses.
  const walktune::bvh::RawClip again = walktune::bvh::ParseBvh(walktune::bvh::FormatBvh(clip), "fuzz");
  if (!SameClip(clip, again)) std::abort();
  return 0;
}
