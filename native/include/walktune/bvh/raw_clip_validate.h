#pragma once

#include "walktune/bvh/raw_clip.h"
#include "walktune/error.h"

namespace walktune::bvh {

// Checks that a clip built or edited in code is one the BVH format can hold and ParseBvh would read
// back as the same clip: at least one joint; one root, first; joints in depth-first order (every
// parent is an ancestor still open in file order); unique names that are single BVH words; at most six
// distinct channels a joint; first_channel and channel_count agreeing with the channel lists;
// frame_count * channel_count values, all finite; a finite positive frame_time. Throws walktune::Error
// naming clip.source and the offending joint or field. ParseBvh's output always passes.
void ValidateRawClip(const RawClip& clip);

}  // namespace walktune::bvh
