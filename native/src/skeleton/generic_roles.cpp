#include <algorithm>
#include <cctype>
#include <string>
#include <vector>

#include "role_matching.h"

namespace walktune::detail {
namespace {

// What a joint's name says it is, before the hierarchy decides between candidates.
enum class Kind {
  kOther,      // No keyword: a helper or an unknown bone; searches pass through it.
  kExcluded,   // Fingers, twist bones, end markers...: never a role.
  kPelvis, kSpine, kNeck, kHead,
  kHip, kKnee, kAnkle, kToe,
  kClavicle,
  kShoulderOrClavicle,  // "shoulder" is the clavicle in some rigs and the upper arm in others.
  kUpperArm, kElbow, kWrist,
};

struct JointInfo {
  int side = -1;  // -1 unsided, 0 left, 1 right.
  Kind kind = Kind::kOther;
  int depth = 0;
};

std::string Lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool Contains(const std::string& s, const char* word) { return s.find(word) != std::string::npos; }

bool ContainsAny(const std::string& s, std::initializer_list<const char*> words) {
  for (const char* w : words)
    if (Contains(s, w)) return true;
  return false;
}

bool EndsWith(const std::string& s, const char* tail) {
  const std::string t = tail;
  return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}

// Leaf markers: "HeadTop_End", "LeftToeEnd", "Bip01 HeadNub", "toe_tip". Matched on the last token's
// own spelling so that words that merely end in the same letters ("ThighBend") are kept.
bool IsEndMarker(const std::vector<std::string>& tokens) {
  if (tokens.empty()) return false;
  const std::string& last = tokens.back();
  const std::string low = Lower(last);
  for (const char* word : {"end", "nub", "top", "tip", "site"})
    if (low == word) return true;
  for (const char* word : {"End", "Nub", "Top", "Tip"})
    if (EndsWith(last, word)) return true;
  return EndsWith(low, "nub");
}

bool IsSeparator(char c) { return c == ' ' || c == '_' || c == '.' || c == '-'; }

JointInfo Classify(const std::string& full_name) {
  JointInfo info;
  std::string name = full_name;
  const size_t colon = name.rfind(':');
  if (colon != std::string::npos) name = name.substr(colon + 1);  // Namespaces: "mixamorig:Hips".
  // Rigify's mechanism and original copies duplicate the deform bones; only the deform ones count.
  if (name.rfind("MCH-", 0) == 0 || name.rfind("ORG-", 0) == 0 || name.rfind("VIS", 0) == 0) {
    info.kind = Kind::kExcluded;
    return info;
  }
  if (name.rfind("DEF-", 0) == 0) name = name.substr(4);
  // Blender's ".001" suffix marks a later segment of a split bone; the first segment is the role.
  const size_t dot = name.rfind('.');
  if (dot != std::string::npos && dot + 1 < name.size() &&
      std::all_of(name.begin() + long(dot) + 1, name.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); })) {
    name = name.substr(0, dot);
    info.kind = Kind::kOther;
    // Keep the side so the later segment does not stop searches on its own side.
    std::string rest = Lower(name);
    if (EndsWith(rest, ".l") || EndsWith(rest, "_l")) info.side = 0;
    if (EndsWith(rest, ".r") || EndsWith(rest, "_r")) info.side = 1;
    return info;
  }

  std::vector<std::string> tokens;
  std::string token;
  for (char c : name) {
    if (IsSeparator(c)) {
      if (!token.empty()) tokens.push_back(token);
      token.clear();
    } else {
      token += c;
    }
  }
  if (!token.empty()) tokens.push_back(token);

  // Sides, in the spellings rigs use: "l"/"left" tokens (thigh_l, Bip01 L Thigh, foot.L),
  // Left*/Right* (LeftUpLeg), and a capital L/R before another capital (LHipJoint, lShldr).
  for (size_t t = 0; t < tokens.size() && info.side < 0; ++t) {
    const std::string low = Lower(tokens[t]);
    if (low == "l" || low == "left") { info.side = 0; tokens.erase(tokens.begin() + long(t)); break; }
    if (low == "r" || low == "right") { info.side = 1; tokens.erase(tokens.begin() + long(t)); break; }
  }
  for (size_t t = 0; t < tokens.size() && info.side < 0; ++t) {
    const std::string low = Lower(tokens[t]);
    if (low.rfind("left", 0) == 0) { info.side = 0; tokens[t] = tokens[t].substr(4); }
    else if (low.rfind("right", 0) == 0) { info.side = 1; tokens[t] = tokens[t].substr(5); }
  }
  if (info.side < 0 && !tokens.empty() && tokens[0].size() >= 3) {
    const char c0 = tokens[0][0], c1 = tokens[0][1];
    if ((c0 == 'L' || c0 == 'l' || c0 == 'R' || c0 == 'r') && std::isupper(static_cast<unsigned char>(c1))) {
      info.side = (c0 == 'L' || c0 == 'l') ? 0 : 1;
      tokens[0] = tokens[0].substr(1);
    }
  }
  std::string base;
  for (const std::string& t : tokens) base += Lower(t);

  if (ContainsAny(base, {"finger", "thumb", "index", "middle", "ring", "pinky", "heel", "twist",
                         "roll", "eye", "jaw", "tongue", "breast", "tail", "teeth", "nose", "brow",
                         "cheek", "hair", "pole", "target", "weapon", "prop"}) ||
      IsEndMarker(tokens)) {
    info.kind = Kind::kExcluded;
    return info;
  }
  if (info.side < 0) {
    if (ContainsAny(base, {"pelvis", "hips", "root"}) || base == "hip") info.kind = Kind::kPelvis;
    else if (Contains(base, "neck")) info.kind = Kind::kNeck;
    else if (Contains(base, "head")) info.kind = Kind::kHead;
    else if (ContainsAny(base, {"spine", "chest", "back", "torso", "abdomen", "waist"})) info.kind = Kind::kSpine;
    else if (ContainsAny(base, {"thigh", "upleg", "upperleg", "knee", "shin", "calf", "leg", "ankle",
                                "foot", "toe", "clavicle", "collar", "shoulder", "arm", "elbow",
                                "wrist", "hand"}))
      info.kind = Kind::kExcluded;  // A limb bone without a side cannot be placed on one.
    return info;
  }
  if (ContainsAny(base, {"thigh", "upleg", "upperleg", "hip"})) info.kind = Kind::kHip;
  else if (ContainsAny(base, {"toe", "ball"})) info.kind = Kind::kToe;
  else if (ContainsAny(base, {"ankle", "foot"})) info.kind = Kind::kAnkle;
  else if (ContainsAny(base, {"knee", "shin", "calf", "leg"})) info.kind = Kind::kKnee;
  else if (ContainsAny(base, {"elbow", "forearm", "lowerarm", "lowarm"})) info.kind = Kind::kElbow;
  else if (ContainsAny(base, {"wrist", "hand"})) info.kind = Kind::kWrist;
  else if (ContainsAny(base, {"clavicle", "collar"})) info.kind = Kind::kClavicle;
  else if (ContainsAny(base, {"shoulder", "shldr"})) info.kind = Kind::kShoulderOrClavicle;
  else if (Contains(base, "arm")) info.kind = Kind::kUpperArm;
  else info.kind = Kind::kExcluded;  // Sided but not a limb joint we drive (pelvis.L, eye.L...).
  return info;
}

class GenericMatcher {
 public:
  GenericMatcher(const std::vector<std::string>& names, const std::vector<int>& parents)
      : parents_(parents), info_(names.size()) {
    for (size_t i = 0; i < names.size(); ++i) {
      info_[i] = Classify(names[i]);
      info_[i].depth = parents[i] < 0 ? 0 : info_[size_t(parents[i])].depth + 1;
    }
  }

  RoleMap Run() {
    RoleMap map;
    for (int s = 0; s < 2; ++s) MapLeg(s, &map.side[s]);
    for (int s = 0; s < 2; ++s) MapArm(s, &map.side[s]);
    map.head = FindHead();
    map.pelvis = FindPelvis({map.side[0].hip, map.side[1].hip, map.head});
    MapTorso(&map);
    return map;
  }

 private:
  int count() const { return int(info_.size()); }
  bool Is(int j, Kind k) const { return j >= 0 && info_[size_t(j)].kind == k; }

  // Limb searches stop at the torso or the other side: a knee is never found above the pelvis.
  bool StopsLimbSearch(int j, int side) const {
    const JointInfo& i = info_[size_t(j)];
    return i.kind == Kind::kPelvis || i.kind == Kind::kSpine || i.kind == Kind::kNeck ||
           i.kind == Kind::kHead || (i.side >= 0 && i.side != side);
  }

  template <class Pred>
  int NearestAncestor(int joint, int side, Pred pred) const {
    if (joint < 0) return -1;
    for (int p = parents_[size_t(joint)]; p >= 0; p = parents_[size_t(p)]) {
      if (info_[size_t(p)].side == side && pred(info_[size_t(p)].kind)) return p;
      if (StopsLimbSearch(p, side)) return -1;
    }
    return -1;
  }

  // Nearest descendant (by depth, then index) of `joint` of kind `k` on `side` or unsided.
  int NearestDescendant(int joint, int side, Kind k) const {
    int best = -1;
    for (int j = joint + 1; j < count(); ++j) {
      if (!Is(j, k) || (info_[size_t(j)].side >= 0 && info_[size_t(j)].side != side)) continue;
      if (!IsAncestor(joint, j)) continue;
      if (best < 0 || info_[size_t(j)].depth < info_[size_t(best)].depth) best = j;
    }
    return best;
  }

  bool IsAncestor(int ancestor, int joint) const {
    for (int p = parents_[size_t(joint)]; p >= 0; p = parents_[size_t(p)])
      if (p == ancestor) return true;
    return false;
  }

  // Among candidates for the lowest joint of a chain, keeps the one whose chain is most complete,
  // then the shallowest: that is how "leg" on a knee is told from "leg" on a helper below it.
  void MapLeg(int side, LimbRoles* l) const {
    int best_score = -1;
    for (int j = 0; j < count(); ++j) {
      if (!Is(j, Kind::kAnkle) || info_[size_t(j)].side != side) continue;
      const int knee = NearestAncestor(j, side, [](Kind k) { return k == Kind::kKnee; });
      const int hip = NearestAncestor(knee >= 0 ? knee : j, side, [](Kind k) { return k == Kind::kHip; });
      const int score = 4 * ((knee >= 0) + (hip >= 0)) - std::min(3, info_[size_t(j)].depth / 8);
      if (score > best_score || (score == best_score && info_[size_t(j)].depth < info_[size_t(l->ankle)].depth)) {
        best_score = score;
        l->ankle = j;
        l->knee = knee;
        l->hip = hip;
      }
    }
    if (l->ankle >= 0) l->toe = NearestDescendant(l->ankle, side, Kind::kToe);
  }

  void MapArm(int side, LimbRoles* l) const {
    int best_score = -1;
    for (int j = 0; j < count(); ++j) {
      if (!Is(j, Kind::kWrist) || info_[size_t(j)].side != side) continue;
      const int elbow = NearestAncestor(j, side, [](Kind k) { return k == Kind::kElbow; });
      const int shoulder = NearestAncestor(elbow >= 0 ? elbow : j, side, [](Kind k) {
        return k == Kind::kUpperArm || k == Kind::kShoulderOrClavicle;
      });
      const int clavicle = NearestAncestor(shoulder, side, [](Kind k) {
        return k == Kind::kClavicle || k == Kind::kShoulderOrClavicle;
      });
      const int score = (elbow >= 0) + (shoulder >= 0) + (clavicle >= 0);
      if (score > best_score || (score == best_score && info_[size_t(j)].depth < info_[size_t(l->wrist)].depth)) {
        best_score = score;
        l->wrist = j;
        l->elbow = elbow;
        l->shoulder = shoulder;
        l->clavicle = clavicle;
      }
    }
  }

  // The shallowest unsided joint named like a head.
  int FindHead() const {
    int head = -1;
    for (int j = 0; j < count(); ++j)
      if (Is(j, Kind::kHead) && (head < 0 || info_[size_t(j)].depth < info_[size_t(head)].depth)) head = j;
    return head;
  }

  int CommonAncestorOrSelf(int a, int b) const {
    if (a < 0) return b;
    if (b < 0) return a;
    for (int x = a; x >= 0; x = parents_[size_t(x)])
      if (x == b || IsAncestor(x, b)) return x;
    return -1;
  }

  // The pelvis carries both legs and the spine: the lowest common ancestor of the hips' parents and
  // the head, or the first joint named like a pelvis above it (biped rigs hang the thighs off the
  // first spine bone; DAZ rigs have a "pelvis" beside the spine under "hip").
  int FindPelvis(std::initializer_list<int> joints) const {
    int start = -1;
    int found = 0;
    for (int j : joints) {
      if (j < 0) continue;
      const int above = parents_[size_t(j)];
      if (above < 0) continue;
      start = found == 0 ? above : CommonAncestorOrSelf(start, above);
      ++found;
      if (start < 0) break;
    }
    if (start >= 0) {
      for (int a = start; a >= 0; a = parents_[size_t(a)])
        if (Is(a, Kind::kPelvis)) return a;
      return start;
    }
    int best = -1;
    for (int j = 0; j < count(); ++j)
      if (Is(j, Kind::kPelvis) && (best < 0 || info_[size_t(j)].depth < info_[size_t(best)].depth)) best = j;
    return best;
  }

  void MapTorso(RoleMap* map) const {
    const int pelvis = map->pelvis;
    const int head = map->head;
    if (head >= 0) {
      for (int p = parents_[size_t(head)]; p >= 0 && Is(p, Kind::kNeck); p = parents_[size_t(p)])
        map->neck.insert(map->neck.begin(), p);
    } else {
      int neck = -1;
      for (int j = 0; j < count(); ++j)
        if (Is(j, Kind::kNeck) && (pelvis < 0 || IsAncestor(pelvis, j)) &&
            (neck < 0 || info_[size_t(j)].depth < info_[size_t(neck)].depth))
          neck = j;
      if (neck >= 0) map->neck.push_back(neck);
    }
    // The spine chain is every unsided joint on the path between the pelvis and the neck (or head).
    const int top = !map->neck.empty() ? map->neck.front() : head;
    if (pelvis < 0 || top < 0 || !IsAncestor(pelvis, top)) return;
    for (int p = parents_[size_t(top)]; p >= 0 && p != pelvis; p = parents_[size_t(p)])
      if (info_[size_t(p)].side < 0 && info_[size_t(p)].kind != Kind::kExcluded)
        map->spine.insert(map->spine.begin(), p);
  }

  const std::vector<int>& parents_;
  std::vector<JointInfo> info_;
};

}  // namespace

RoleMap MapGenericRoles(const std::vector<std::string>& names, const std::vector<int>& parents) {
  return GenericMatcher(names, parents).Run();
}

}  // namespace walktune::detail
