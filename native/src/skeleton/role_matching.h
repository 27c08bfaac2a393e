#pragma once

#include <string>
#include <vector>

#include "walktune/skeleton/roles.h"

namespace walktune::detail {

// How well a preset fits a skeleton, compared lexicographically: first the roles the procedure needs,
// then all roles, then how much of the preset's expected structure (its joints, each under its
// expected ancestor) the skeleton shows. The last term separates presets whose names overlap, such
// as cgspeed's and Mixamo's.
struct PresetFit {
  int required_roles = 0;
  int mapped_roles = 0;
  int structure = 0;
  bool BetterThan(const PresetFit& o) const {
    if (required_roles != o.required_roles) return required_roles > o.required_roles;
    if (mapped_roles != o.mapped_roles) return mapped_roles > o.mapped_roles;
    return structure > o.structure;
  }
};

// Roles mapped out of 20: pelvis, head, spine chain, neck chain and 8 per side.
int CountMappedRoles(const RoleMap& map);
// Mapped roles among the 16 that IsComplete requires.
int CountRequiredRoles(const RoleMap& map);

// Name-table presets (every preset but "generic"). Returns false when `preset` is not one of them.
bool MapTablePreset(const std::string& preset, const std::vector<std::string>& names,
                    const std::vector<int>& parents, RoleMap* map, int* structure);

// Keyword and hierarchy matcher for skeletons no table knows.
RoleMap MapGenericRoles(const std::vector<std::string>& names, const std::vector<int>& parents);

}  // namespace walktune::detail
