#pragma once

#include <string>
#include <vector>

namespace walktune {

enum class Side { kLeft = 0, kRight = 1 };
inline const char* SideName(Side s) { return s == Side::kLeft ? "L" : "R"; }

// Joints of one side that the procedure drives. -1 when not mapped.
struct LimbRoles {
  int hip = -1, knee = -1, ankle = -1, toe = -1;
  int clavicle = -1, shoulder = -1, elbow = -1, wrist = -1;
};

// Joint roles of a humanoid: which joint is the pelvis, the spine chain, the neck, the head, and per
// side the leg and arm joints. The procedure is defined on roles, so it runs on any mapped skeleton.
struct RoleMap {
  std::string preset;              // Name of the preset that matched ("cmu_cgspeed", "mixamo", ...).
  int pelvis = -1;
  std::vector<int> spine;          // From the pelvis upward, excluding it; may be empty.
  std::vector<int> neck;           // From the chest upward; may be empty.
  int head = -1;
  LimbRoles side[2];               // Indexed by Side.

  const LimbRoles& limb(Side s) const { return side[int(s)]; }
  // True when every role the procedure needs (pelvis, head, and per side hip, knee, ankle, toe,
  // shoulder, elbow, wrist) is mapped; otherwise lists the missing roles in `missing`.
  bool IsComplete(std::vector<std::string>* missing = nullptr) const;
};

// Per joint, whether it is the pelvis or hangs below it: the body the procedure drives. A joint above
// the pelvis (a static placeholder root carrying nothing) or beside it is not; with no pelvis mapped,
// every joint counts. parents[i] < i.
std::vector<char> BodyJoints(const std::vector<int>& parents, const RoleMap& roles);

// Names of the presets, in the order auto-detection tries them.
std::vector<std::string> RolePresetNames();

// Maps joint names to roles. preset "auto" tries each preset and keeps the one that maps the most
// roles (ties: the first). Throws walktune::Error naming the preset when an explicit one is unknown.
// Precisely, presets are ranked by required roles mapped, then all roles mapped (spine and neck count
// one each), then structure: how many of the preset's joints exist under their expected ancestor
// (this tells cgspeed from a namespace-less Mixamo rig). Name presets ignore a "namespace:" prefix.
// "generic" matches keywords and sides case-insensitively and uses the hierarchy to choose (the hip
// nearest above the knee, a "shoulder" above the upper arm is the clavicle, the pelvis is the common
// ancestor of both legs and the head). parents[i] must be < i (-1 for roots); throws otherwise.
RoleMap MapRoles(const std::vector<std::string>& names, const std::vector<int>& parents,
                 const std::string& preset = "auto");

}  // namespace walktune
