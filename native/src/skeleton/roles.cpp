#include "walktune/skeleton/roles.h"

#include <string>

#include "role_matching.h"
#include "walktune/error.h"

namespace walktune {
namespace {

void CheckHierarchy(const std::vector<std::string>& names, const std::vector<int>& parents) {
  if (names.size() != parents.size())
    throw Error("MapRoles: " + std::to_string(names.size()) + " names but " +
                std::to_string(parents.size()) + " parents");
  for (size_t i = 0; i < parents.size(); ++i)
    if (parents[i] < -1 || parents[i] >= int(i))
      throw Error("MapRoles: joint " + std::to_string(i) + " '" + names[i] + "' has parent " +
                  std::to_string(parents[i]) + "; parents must come before their children");
}

}  // namespace

namespace detail {

int CountRequiredRoles(const RoleMap& map) {
  int n = (map.pelvis >= 0) + (map.head >= 0);
  for (const LimbRoles& l : map.side)
    n += (l.hip >= 0) + (l.knee >= 0) + (l.ankle >= 0) + (l.toe >= 0) + (l.shoulder >= 0) +
         (l.elbow >= 0) + (l.wrist >= 0);
  return n;
}

int CountMappedRoles(const RoleMap& map) {
  int n = CountRequiredRoles(map) + !map.spine.empty() + !map.neck.empty();
  for (const LimbRoles& l : map.side) n += (l.clavicle >= 0);
  return n;
}

}  // namespace detail

bool RoleMap::IsComplete(std::vector<std::string>* missing) const {
  std::vector<std::string> out;
  if (pelvis < 0) out.push_back("pelvis");
  if (head < 0) out.push_back("head");
  for (int s = 0; s < 2; ++s) {
    const LimbRoles& l = side[s];
    const std::string suffix = std::string(".") + SideName(Side(s));
    const std::pair<int, const char*> required[] = {{l.hip, "hip"},           {l.knee, "knee"},
                                                    {l.ankle, "ankle"},       {l.toe, "toe"},
                                                    {l.shoulder, "shoulder"}, {l.elbow, "elbow"},
                                                    {l.wrist, "wrist"}};
    for (const auto& r : required)
      if (r.first < 0) out.push_back(r.second + suffix);
  }
  const bool complete = out.empty();
  if (missing) *missing = std::move(out);
  return complete;
}

std::vector<char> BodyJoints(const std::vector<int>& parents, const RoleMap& roles) {
  const int n = int(parents.size());
  if (roles.pelvis < 0 || roles.pelvis >= n) return std::vector<char>(size_t(n), 1);
  std::vector<char> body(size_t(n), 0);
  body[size_t(roles.pelvis)] = 1;
  for (int j = roles.pelvis + 1; j < n; ++j)
    if (parents[size_t(j)] >= 0 && parents[size_t(j)] < j) body[size_t(j)] = body[size_t(parents[size_t(j)])];
  return body;
}

std::vector<std::string> RolePresetNames() {
  return {"cmu_cgspeed", "cmu_3dsmax", "mixamo", "rigify_metarig", "rigify_generated", "generic"};
}

RoleMap MapRoles(const std::vector<std::string>& names, const std::vector<int>& parents,
                 const std::string& preset) {
  CheckHierarchy(names, parents);
  if (preset == "generic") {
    RoleMap map = detail::MapGenericRoles(names, parents);
    map.preset = "generic";
    return map;
  }
  if (preset != "auto") {
    RoleMap map;
    int structure = 0;
    if (!detail::MapTablePreset(preset, names, parents, &map, &structure)) {
      std::string known;
      for (const std::string& p : RolePresetNames()) known += " " + p;
      throw Error("unknown role preset '" + preset + "'; known presets: auto" + known);
    }
    map.preset = preset;
    return map;
  }
  RoleMap best;
  detail::PresetFit best_fit;
  bool have_best = false;
  for (const std::string& p : RolePresetNames()) {
    RoleMap map;
    int structure = 0;
    if (p == "generic")
      map = detail::MapGenericRoles(names, parents);
    else
      detail::MapTablePreset(p, names, parents, &map, &structure);
    map.preset = p;
    const detail::PresetFit fit{detail::CountRequiredRoles(map), detail::CountMappedRoles(map),
                                structure};
    if (!have_best || fit.BetterThan(best_fit)) {
      best = std::move(map);
      best_fit = fit;
      have_best = true;
    }
  }
  return best;
}

}  // namespace walktune
