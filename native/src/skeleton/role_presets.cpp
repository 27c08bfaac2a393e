#include <string>
#include <vector>

#include "role_matching.h"

namespace walktune::detail {
namespace {

enum class Slot { kNone, kPelvis, kSpine, kNeck, kHead, kHip, kKnee, kAnkle, kToe, kClavicle, kShoulder, kElbow, kWrist };

// One joint a preset expects. In names, "$Side" stands for Left/Right and "$S" for L/R; entries
// without them are unsided. `ancestor` is the joint expected above it ("" for a root); it only
// scores structure, because real rigs insert helper bones that a strict parent test would reject.
struct Entry {
  const char* name;
  const char* ancestor;
  Slot slot;
};

// Turns a joint name into the name the preset's table uses, or "" when the joint cannot match.
enum class NameRule { kName, kRigifyDeform, kRigifyOriginal };

struct Preset {
  const char* name;
  std::vector<NameRule> rules;  // Tried in order; the first rule that finds an entry wins for it.
  std::vector<Entry> entries;   // Spine and neck entries in order from the pelvis upward.
};

const std::vector<Entry> kRigifyEntries = {
    {"spine", "", Slot::kPelvis},
    {"spine.001", "spine", Slot::kSpine},
    {"spine.002", "spine.001", Slot::kSpine},
    {"spine.003", "spine.002", Slot::kSpine},
    {"spine.004", "spine.003", Slot::kNeck},
    {"spine.005", "spine.004", Slot::kNeck},
    {"spine.006", "spine.005", Slot::kHead},
    {"thigh.$S", "spine", Slot::kHip},
    {"shin.$S", "thigh.$S", Slot::kKnee},
    {"foot.$S", "shin.$S", Slot::kAnkle},
    {"toe.$S", "foot.$S", Slot::kToe},
    {"shoulder.$S", "spine.003", Slot::kClavicle},
    {"upper_arm.$S", "shoulder.$S", Slot::kShoulder},
    {"forearm.$S", "upper_arm.$S", Slot::kElbow},
    {"hand.$S", "forearm.$S", Slot::kWrist},
};

const std::vector<Preset>& Presets() {
  static const std::vector<Preset> presets = {
      {"cmu_cgspeed",
       {NameRule::kName},
       {
           {"Hips", "", Slot::kPelvis},
           {"$SHipJoint", "Hips", Slot::kNone},  // Carries the hip offset; not driven.
           {"$SideUpLeg", "$SHipJoint", Slot::kHip},
           {"$SideLeg", "$SideUpLeg", Slot::kKnee},
           {"$SideFoot", "$SideLeg", Slot::kAnkle},
           {"$SideToeBase", "$SideFoot", Slot::kToe},
           {"LowerBack", "Hips", Slot::kSpine},
           {"Spine", "LowerBack", Slot::kSpine},
           {"Spine1", "Spine", Slot::kSpine},
           {"Neck", "Spine1", Slot::kNeck},
           {"Neck1", "Neck", Slot::kNeck},
           {"Head", "Neck1", Slot::kHead},
           {"$SideShoulder", "Spine1", Slot::kClavicle},
           {"$SideArm", "$SideShoulder", Slot::kShoulder},
           {"$SideForeArm", "$SideArm", Slot::kElbow},
           {"$SideHand", "$SideForeArm", Slot::kWrist},
       }},
      {"cmu_3dsmax",
       {NameRule::kName},
       {
           {"Hips", "", Slot::kPelvis},
           {"$SideHip", "Hips", Slot::kHip},
           {"$SideKnee", "$SideHip", Slot::kKnee},
           {"$SideAnkle", "$SideKnee", Slot::kAnkle},
           {"$SideToe", "$SideAnkle", Slot::kToe},
           {"Chest", "Hips", Slot::kSpine},
           {"Chest2", "Chest", Slot::kSpine},
           {"Chest3", "Chest2", Slot::kSpine},
           {"Chest4", "Chest3", Slot::kSpine},
           {"Neck", "Chest", Slot::kNeck},
           {"Head", "Neck", Slot::kHead},
           {"$SideCollar", "Chest", Slot::kClavicle},
           {"$SideShoulder", "$SideCollar", Slot::kShoulder},
           {"$SideElbow", "$SideShoulder", Slot::kElbow},
           {"$SideWrist", "$SideElbow", Slot::kWrist},
       }},
      {"mixamo",
       {NameRule::kName},
       {
           {"Hips", "", Slot::kPelvis},
           {"Spine", "Hips", Slot::kSpine},
           {"Spine1", "Spine", Slot::kSpine},
           {"Spine2", "Spine1", Slot::kSpine},
           {"Neck", "Spine2", Slot::kNeck},
           {"Head", "Neck", Slot::kHead},
           {"$SideUpLeg", "Hips", Slot::kHip},
           {"$SideLeg", "$SideUpLeg", Slot::kKnee},
           {"$SideFoot", "$SideLeg", Slot::kAnkle},
           {"$SideToeBase", "$SideFoot", Slot::kToe},
           {"$SideShoulder", "Spine2", Slot::kClavicle},
           {"$SideArm", "$SideShoulder", Slot::kShoulder},
           {"$SideForeArm", "$SideArm", Slot::kElbow},
           {"$SideHand", "$SideForeArm", Slot::kWrist},
       }},
      {"rigify_metarig", {NameRule::kName}, kRigifyEntries},
      // A generated rig keeps the metarig's names on its deform (DEF-) and original (ORG-) bones;
      // the deform bones are the ones that move the mesh, so they are preferred. Split limbs add
      // DEF-thigh.L.001 and so on, which never match, so the first segment is the one mapped.
      {"rigify_generated", {NameRule::kRigifyDeform, NameRule::kRigifyOriginal}, kRigifyEntries},
  };
  return presets;
}

std::string Expand(const char* pattern, int side) {
  std::string s = pattern;
  const char* side_word = side == 0 ? "Left" : "Right";
  const char* side_letter = side == 0 ? "L" : "R";
  for (size_t at; (at = s.find("$Side")) != std::string::npos;) s.replace(at, 5, side_word);
  for (size_t at; (at = s.find("$S")) != std::string::npos;) s.replace(at, 2, side_letter);
  return s;
}

bool IsSided(const char* pattern) { return std::string(pattern).find("$S") != std::string::npos; }

// Every rule first drops a namespace ("mixamorig:", "Armature:"): importers add them to any layout.
std::string ApplyRule(NameRule rule, const std::string& full_name) {
  const size_t colon = full_name.rfind(':');
  const std::string name = colon == std::string::npos ? full_name : full_name.substr(colon + 1);
  switch (rule) {
    case NameRule::kName:
      return name;
    case NameRule::kRigifyDeform:
      return name.rfind("DEF-", 0) == 0 ? name.substr(4) : std::string();
    case NameRule::kRigifyOriginal:
      return name.rfind("ORG-", 0) == 0 ? name.substr(4) : std::string();
  }
  return std::string();
}

int FindJoint(const Preset& preset, const std::vector<std::string>& names, const std::string& wanted) {
  for (NameRule rule : preset.rules)
    for (size_t i = 0; i < names.size(); ++i)
      if (ApplyRule(rule, names[i]) == wanted) return int(i);
  return -1;
}

bool IsAncestor(const std::vector<int>& parents, int ancestor, int joint) {
  for (int p = parents[size_t(joint)]; p >= 0; p = parents[size_t(p)])
    if (p == ancestor) return true;
  return false;
}

void Assign(RoleMap* map, Slot slot, int side, int joint) {
  LimbRoles& l = map->side[side < 0 ? 0 : side];
  switch (slot) {
    case Slot::kNone: break;
    case Slot::kPelvis: map->pelvis = joint; break;
    case Slot::kSpine: map->spine.push_back(joint); break;
    case Slot::kNeck: map->neck.push_back(joint); break;
    case Slot::kHead: map->head = joint; break;
    case Slot::kHip: l.hip = joint; break;
    case Slot::kKnee: l.knee = joint; break;
    case Slot::kAnkle: l.ankle = joint; break;
    case Slot::kToe: l.toe = joint; break;
    case Slot::kClavicle: l.clavicle = joint; break;
    case Slot::kShoulder: l.shoulder = joint; break;
    case Slot::kElbow: l.elbow = joint; break;
    case Slot::kWrist: l.wrist = joint; break;
  }
}

}  // namespace

bool MapTablePreset(const std::string& preset_name, const std::vector<std::string>& names,
                    const std::vector<int>& parents, RoleMap* map, int* structure) {
  const Preset* preset = nullptr;
  for (const Preset& p : Presets())
    if (preset_name == p.name) preset = &p;
  if (!preset) return false;
  *map = RoleMap();
  *structure = 0;
  for (const Entry& e : preset->entries) {
    const bool sided = IsSided(e.name);
    for (int side = 0; side < (sided ? 2 : 1); ++side) {
      const int joint = FindJoint(*preset, names, Expand(e.name, side));
      if (joint < 0) continue;
      Assign(map, e.slot, sided ? side : -1, joint);
      ++*structure;
      if (e.ancestor[0] == '\0') {
        *structure += parents[size_t(joint)] < 0;
      } else {
        const int ancestor = FindJoint(*preset, names, Expand(e.ancestor, side));
        *structure += ancestor >= 0 && IsAncestor(parents, ancestor, joint);
      }
    }
  }
  return true;
}

}  // namespace walktune::detail
