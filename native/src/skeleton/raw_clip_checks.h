#pragma once

#include <vector>

#include "walktune/bvh/raw_clip.h"
#include "walktune/math/euler.h"

namespace walktune::detail {

// Where one joint's channels sit in a motion row, resolved once so that the per-frame loops of import
// and export index columns directly instead of searching channel lists.
struct JointChannelLayout {
  int position_column[3] = {-1, -1, -1};  // Column of X/Y/Z position, -1 when the joint has none.
  int rotation_column[3] = {-1, -1, -1};  // Columns in `order`'s channel order; -1 past rotation_count.
  int rotation_count = 0;                 // Rotation channels actually in the file (0-3).
  RotationOrder order = RotationOrder::kZYX;  // File order, completed with absent axes at the end.
  bool has_position() const {
    return position_column[0] >= 0 || position_column[1] >= 0 || position_column[2] >= 0;
  }
};

// Checks the hierarchy and channel lists of a raw clip (not its values) and resolves the columns.
// `columns_from_layout` recomputes first_channel/channel_count from the channel lists instead of
// requiring the stored ones to agree (export writes a fresh layout). Throws walktune::Error naming
// the clip and the joint.
std::vector<JointChannelLayout> CheckRawClipLayout(const bvh::RawClip& clip, bool columns_from_layout);

// Checks frame count, frame time and that values has frame_count * channel_count finite numbers.
void CheckRawClipValues(const bvh::RawClip& clip);

}  // namespace walktune::detail
