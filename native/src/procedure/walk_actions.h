#pragma once

#include <cstdint>

namespace walktune::procedure_internal {

// What the pose job does at a joint, decided once by BuildWalkRig from the role map.
enum class Action : uint8_t {
  kNone,      // Follows its parent (identity pose rotation, rest translation).
  kPelvis,    // Root motion and pelvis rotation.
  kSpine,     // Share of the chest rotation relative to the pelvis.
  kNeck,      // Share of the head rotation relative to the chest.
  kHead,
  kHip,       // Aimed at the IK knee.
  kKnee,      // Aimed at the planned ankle.
  kAnkle,     // Foot orientation in the walking frame.
  kToe,
  kClavicle,
  kShoulder,  // Upper arm aimed relative to the chest.
  kElbow,
  kWrist,
};

}  // namespace walktune::procedure_internal
