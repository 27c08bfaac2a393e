#include "walktune/skeleton/roles.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "skeleton_list.h"
#include "test_paths.h"
#include "walktune/bvh/bvh_reader.h"
#include "walktune/error.h"

namespace walktune {
namespace {

using testing::JointList;
using testing::ReadJointList;

// Expected roles by joint name, so a failure says which joint went where.
struct Expected {
  std::string pelvis, head;
  std::vector<std::string> spine, neck;
  // Per side: hip knee ankle toe clavicle shoulder elbow wrist ("" = unmapped).
  std::vector<std::string> limb[2];
};

std::string NameOf(const JointList& list, int joint) { return joint < 0 ? "" : list.names[size_t(joint)]; }

void ExpectRoles(const JointList& list, const RoleMap& map, const Expected& e) {
  EXPECT_EQ(NameOf(list, map.pelvis), e.pelvis);
  EXPECT_EQ(NameOf(list, map.head), e.head);
  std::vector<std::string> spine, neck;
  for (int j : map.spine) spine.push_back(NameOf(list, j));
  for (int j : map.neck) neck.push_back(NameOf(list, j));
  EXPECT_EQ(spine, e.spine);
  EXPECT_EQ(neck, e.neck);
  for (int s = 0; s < 2; ++s) {
    const LimbRoles& l = map.side[s];
    const std::vector<std::string> got = {NameOf(list, l.hip),      NameOf(list, l.knee),
                                          NameOf(list, l.ankle),    NameOf(list, l.toe),
                                          NameOf(list, l.clavicle), NameOf(list, l.shoulder),
                                          NameOf(list, l.elbow),    NameOf(list, l.wrist)};
    EXPECT_EQ(got, e.limb[s]) << "side " << SideName(Side(s));
  }
}

Expected CgspeedExpected() {
  Expected e;
  e.pelvis = "Hips";
  e.head = "Head";
  e.spine = {"LowerBack", "Spine", "Spine1"};
  e.neck = {"Neck", "Neck1"};
  e.limb[0] = {"LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase", "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand"};
  e.limb[1] = {"RightUpLeg", "RightLeg", "RightFoot", "RightToeBase", "RightShoulder", "RightArm", "RightForeArm", "RightHand"};
  return e;
}

Expected MixamoExpected(const std::string& p) {
  Expected e;
  e.pelvis = p + "Hips";
  e.head = p + "Head";
  e.spine = {p + "Spine", p + "Spine1", p + "Spine2"};
  e.neck = {p + "Neck"};
  for (int s = 0; s < 2; ++s) {
    const std::string side = p + (s == 0 ? "Left" : "Right");
    e.limb[s] = {side + "UpLeg",    side + "Leg", side + "Foot",    side + "ToeBase",
                 side + "Shoulder", side + "Arm", side + "ForeArm", side + "Hand"};
  }
  return e;
}

Expected RigifyExpected(const std::string& p) {
  Expected e;
  e.pelvis = p + "spine";
  e.head = p + "spine.006";
  e.spine = {p + "spine.001", p + "spine.002", p + "spine.003"};
  e.neck = {p + "spine.004", p + "spine.005"};
  for (int s = 0; s < 2; ++s) {
    const std::string x = s == 0 ? ".L" : ".R";
    e.limb[s] = {p + "thigh" + x,    p + "shin" + x,      p + "foot" + x,    p + "toe" + x,
                 p + "shoulder" + x, p + "upper_arm" + x, p + "forearm" + x, p + "hand" + x};
  }
  return e;
}

TEST(RolesTest, BodyJointsAreThePelvisAndWhatHangsBelowIt) {
  // A static placeholder root above the hips and a prop beside them are not part of the body.
  const std::vector<int> parents = {-1, 0, 1, 2, 1, 0};
  RoleMap map;
  map.pelvis = 1;
  EXPECT_EQ(BodyJoints(parents, map), (std::vector<char>{0, 1, 1, 1, 1, 0}));
  map.pelvis = -1;
  EXPECT_EQ(BodyJoints(parents, map), std::vector<char>(6, 1));
}

TEST(RolesTest, PresetNamesInDetectionOrder) {
  EXPECT_EQ(RolePresetNames(), (std::vector<std::string>{"cmu_cgspeed", "cmu_3dsmax", "mixamo", "rigify_metarig",
                                                          "rigify_generated", "generic"}));
}

TEST(RolesTest, CmuCgspeedPreset) {
  const JointList list = ReadJointList("cmu_cgspeed.txt");
  const RoleMap map = MapRoles(list.names, list.parents, "cmu_cgspeed");
  EXPECT_EQ(map.preset, "cmu_cgspeed");
  ExpectRoles(list, map, CgspeedExpected());
  EXPECT_TRUE(map.IsComplete());
}

TEST(RolesTest, NamespacesDoNotHideTheCgspeedLayout) {
  JointList list = ReadJointList("cmu_cgspeed.txt");
  for (std::string& n : list.names) n = "Armature:" + n;
  const RoleMap map = MapRoles(list.names, list.parents);
  EXPECT_EQ(map.preset, "cmu_cgspeed");
  EXPECT_TRUE(map.IsComplete());
  EXPECT_EQ(NameOf(list, map.spine.front()), "Armature:LowerBack");
}

TEST(RolesTest, CmuThreeDsMaxPresetReadsShoulderAsTheUpperArm) {
  const JointList list = ReadJointList("cmu_3dsmax.txt");
  const RoleMap map = MapRoles(list.names, list.parents, "cmu_3dsmax");
  Expected e;
  e.pelvis = "Hips";
  e.head = "Head";
  e.spine = {"Chest", "Chest2", "Chest3", "Chest4"};
  e.neck = {"Neck"};
  e.limb[0] = {"LeftHip", "LeftKnee", "LeftAnkle", "LeftToe", "LeftCollar", "LeftShoulder", "LeftElbow", "LeftWrist"};
  e.limb[1] = {"RightHip", "RightKnee", "RightAnkle", "RightToe", "RightCollar", "RightShoulder", "RightElbow", "RightWrist"};
  ExpectRoles(list, map, e);
  EXPECT_TRUE(map.IsComplete());
  // The same names under the cgspeed preset mean something else, and it maps far less.
  const RoleMap wrong = MapRoles(list.names, list.parents, "cmu_cgspeed");
  EXPECT_EQ(NameOf(list, wrong.side[0].clavicle), "LeftShoulder");
  EXPECT_FALSE(wrong.IsComplete());
}

TEST(RolesTest, MixamoPresetWithAnyNamespace) {
  for (const auto& [file, prefix] : std::vector<std::pair<std::string, std::string>>{
           {"mixamo.txt", "mixamorig:"}, {"mixamo_other_prefix.txt", "Character1:"}, {"mixamo_no_prefix.txt", ""}}) {
    SCOPED_TRACE(file);
    const JointList list = ReadJointList(file);
    const RoleMap map = MapRoles(list.names, list.parents, "mixamo");
    ExpectRoles(list, map, MixamoExpected(prefix));
    EXPECT_TRUE(map.IsComplete());
  }
}

TEST(RolesTest, RigifyMetarigPreset) {
  const JointList list = ReadJointList("rigify_metarig.txt");
  const RoleMap map = MapRoles(list.names, list.parents, "rigify_metarig");
  ExpectRoles(list, map, RigifyExpected(""));
  EXPECT_TRUE(map.IsComplete());
}

TEST(RolesTest, RigifyGeneratedPresetMapsFirstDeformSegments) {
  const JointList list = ReadJointList("rigify_generated.txt");
  const RoleMap map = MapRoles(list.names, list.parents, "rigify_generated");
  ExpectRoles(list, map, RigifyExpected("DEF-"));
  EXPECT_TRUE(map.IsComplete());
}

TEST(RolesTest, RigifyGeneratedFallsBackToOriginalBones) {
  // Without deform bones (e.g. a rig exported with DEF- bones stripped), the ORG- copies are used.
  JointList list = ReadJointList("rigify_generated.txt");
  for (std::string& n : list.names)
    if (n.rfind("DEF-", 0) == 0) n = "gone-" + n;
  const RoleMap map = MapRoles(list.names, list.parents, "rigify_generated");
  ExpectRoles(list, map, RigifyExpected("ORG-"));
}

TEST(RolesTest, GenericOnUnrealMannequin) {
  const JointList list = ReadJointList("generic_ue_mannequin.txt");
  const RoleMap map = MapRoles(list.names, list.parents, "generic");
  Expected e;
  e.pelvis = "pelvis";
  e.head = "head";
  e.spine = {"spine_01", "spine_02", "spine_03"};
  e.neck = {"neck_01"};
  for (int s = 0; s < 2; ++s) {
    const std::string x = s == 0 ? "_l" : "_r";
    e.limb[s] = {"thigh" + x, "calf" + x, "foot" + x, "ball" + x, "clavicle" + x, "upperarm" + x, "lowerarm" + x, "hand" + x};
  }
  ExpectRoles(list, map, e);
  EXPECT_EQ(map.preset, "generic");
  EXPECT_TRUE(map.IsComplete());
}

TEST(RolesTest, GenericOnBipedUsesTheHierarchyForThePelvis) {
  const JointList list = ReadJointList("generic_biped.txt");
  const RoleMap map = MapRoles(list.names, list.parents, "generic");
  Expected e;
  e.pelvis = "Bip01_Pelvis";
  e.head = "Bip01_Head";
  e.spine = {"Bip01_Spine", "Bip01_Spine1", "Bip01_Spine2"};
  e.neck = {"Bip01_Neck"};
  for (int s = 0; s < 2; ++s) {
    const std::string x = s == 0 ? "Bip01_L_" : "Bip01_R_";
    e.limb[s] = {x + "Thigh", x + "Calf", x + "Foot", x + "Toe0", x + "Clavicle", x + "UpperArm", x + "Forearm", x + "Hand"};
  }
  ExpectRoles(list, map, e);
}

TEST(RolesTest, GenericOnDazGenesisSkipsTwistBones) {
  const JointList list = ReadJointList("generic_daz_genesis.txt");
  const RoleMap map = MapRoles(list.names, list.parents, "generic");
  Expected e;
  e.pelvis = "hip";
  e.head = "head";
  e.spine = {"abdomenLower", "abdomenUpper", "chestLower", "chestUpper"};
  e.neck = {"neckLower", "neckUpper"};
  for (int s = 0; s < 2; ++s) {
    const std::string x = s == 0 ? "l" : "r";
    e.limb[s] = {x + "ThighBend", x + "Shin", x + "Foot", x + "Toe", x + "Collar", x + "ShldrBend", x + "ForearmBend", x + "Hand"};
  }
  ExpectRoles(list, map, e);
}

TEST(RolesTest, GenericOnCgspeedNamesTellsClavicleFromShoulderByHierarchy) {
  const JointList list = ReadJointList("cmu_cgspeed.txt");
  const RoleMap map = MapRoles(list.names, list.parents, "generic");
  ExpectRoles(list, map, CgspeedExpected());
}

TEST(RolesTest, GenericOnThreeDsMaxNamesTellsShoulderFromCollar) {
  const JointList list = ReadJointList("cmu_3dsmax.txt");
  const RoleMap map = MapRoles(list.names, list.parents, "generic");
  EXPECT_EQ(NameOf(list, map.side[0].clavicle), "LeftCollar");
  EXPECT_EQ(NameOf(list, map.side[0].shoulder), "LeftShoulder");
  EXPECT_EQ(NameOf(list, map.side[1].elbow), "RightElbow");
  EXPECT_TRUE(map.IsComplete());
}

TEST(RolesTest, AutoPicksTheRightPreset) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"cmu_cgspeed.txt", "cmu_cgspeed"},           {"cmu_3dsmax.txt", "cmu_3dsmax"},
      {"mixamo.txt", "mixamo"},                     {"mixamo_other_prefix.txt", "mixamo"},
      {"mixamo_no_prefix.txt", "mixamo"},           {"rigify_metarig.txt", "rigify_metarig"},
      {"rigify_generated.txt", "rigify_generated"}, {"generic_ue_mannequin.txt", "generic"},
      {"generic_biped.txt", "generic"},             {"generic_daz_genesis.txt", "generic"},
  };
  for (const auto& [file, preset] : cases) {
    const JointList list = ReadJointList(file);
    const RoleMap map = MapRoles(list.names, list.parents);
    EXPECT_EQ(map.preset, preset) << file;
    std::vector<std::string> missing;
    EXPECT_TRUE(map.IsComplete(&missing)) << file << " misses " << ::testing::PrintToString(missing);
  }
}

TEST(RolesTest, IsCompleteListsMissingRoles) {
  const JointList list = ReadJointList("incomplete_legs_only.txt");
  const RoleMap map = MapRoles(list.names, list.parents);
  EXPECT_EQ(NameOf(list, map.pelvis), "Pelvis");
  EXPECT_EQ(NameOf(list, map.side[1].knee), "Shin.R");
  std::vector<std::string> missing;
  EXPECT_FALSE(map.IsComplete(&missing));
  EXPECT_EQ(missing, (std::vector<std::string>{"head", "toe.L", "shoulder.L", "elbow.L", "wrist.L", "toe.R",
                                               "shoulder.R", "elbow.R", "wrist.R"}));
  RoleMap empty;
  EXPECT_FALSE(empty.IsComplete(&missing));
  EXPECT_EQ(missing.size(), 16u);
}

TEST(RolesTest, RejectsBadInput) {
  const JointList list = ReadJointList("cmu_cgspeed.txt");
  try {
    MapRoles(list.names, list.parents, "maya_hik");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("maya_hik"), std::string::npos) << e.what();
  }
  std::vector<int> parents = list.parents;
  parents[3] = 7;
  EXPECT_THROW(MapRoles(list.names, parents), Error);
  parents.pop_back();
  EXPECT_THROW(MapRoles(list.names, parents), Error);
  EXPECT_NO_THROW(MapRoles({}, {}));
}

TEST(RolesTest, AutoGivesCompleteCgspeedOnAllSharedClips) {
  WALKTUNE_REQUIRE_SHARED_MOCAP();
  int clips = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::SharedMocapDir())) {
    if (entry.path().extension() != ".bvh") continue;
    const bvh::RawClip clip = bvh::ReadBvhFile(entry.path().string());
    std::vector<std::string> names;
    std::vector<int> parents;
    for (const bvh::RawJoint& j : clip.joints) {
      names.push_back(j.name);
      parents.push_back(j.parent);
    }
    const RoleMap map = MapRoles(names, parents);
    EXPECT_EQ(map.preset, "cmu_cgspeed") << entry.path().filename();
    std::vector<std::string> missing;
    EXPECT_TRUE(map.IsComplete(&missing)) << entry.path().filename();
    EXPECT_EQ(map.spine.size(), 3u);
    EXPECT_EQ(map.neck.size(), 2u);
    ++clips;
  }
  EXPECT_EQ(clips, 22);
}

}  // namespace
}  // namespace walktune
