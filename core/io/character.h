// The user's own character (issue 14): a skinned glTF (.glb) rig, or a BVH skeleton
// (character_bvh.cpp), that our motion is retargeted onto, written back as .glb with its own mesh
// and skin plus the animation (or .fbx, also for FBX characters read with assimp), or as .bvh on its
// skeleton.
//
// Reading: the first skin's joints (with their inverse bind matrices, kept as written), every
// node's rest TRS and world rest matrix, and the mesh primitives that carry JOINTS_0/WEIGHTS_0.
// The skin joints are mapped onto the 24 SMPL joints by the BVH retargeter's mapping
// (mapHumanoidSkeleton: Mixamo "mixamorig:", Unreal "pelvis/thigh_l", CC_Base_, Rigify "DEF-",
// CMU, generic) on offsets = world rest deltas.
//
// Retargeting (per frame, SMPL global rotations G by FK): each mapped node n (SMPL joint j) gets the
// world rotation G(j) * Gref(j)^-1 * Qrest(n), where Qrest(n) is its world rest rotation and Gref(j)
// the SMPL global rotation that lays SMPL's rest bones along the character's rest bones
// (parent's Gref then the shortest arc onto the character's bone to the node mapped to the next
// SMPL joint; pelvis and chest: full frames from up + left-right). So SMPL at rest in the
// character's rest pose reproduces that rest pose, and a T-posed SMPL drives an A- or arms-down
// character correctly. Unmapped nodes (fingers, twist, toe ends, nodes above the hips) hold their
// rest local transform. The hips node's world position is rest + ratio * (our pelvis - our rest
// pelvis), ratio = character hip height / ours (rest, above y = 0): the root path scales with the
// legs. Then two-bone IK per leg (hip, knee, ankle nodes; bend plane kept, the ankle's world
// rotation kept) puts each ankle at ours scaled the same way about the root, its height counted from
// the character's rest ankle height, raised where a foot node would go under the floor, so legs
// whose segments scale unlike ours keep their feet planted. Not handled: non-uniform node scale
// inside the skeleton (rotations assume uniform scale).
//
// Writing (.glb): the character's glTF model copied as is, its animations replaced by one LINEAR
// animation "Marionette": a rotation channel per mapped node, a translation channel on the hips,
// keys at frame / fps seconds, all data appended to buffer 0.
#pragma once
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/motion/motion.h"

namespace tinygltf {
class Model;
}

namespace mar {

struct CharacterNode {
    std::string name;
    int parent = -1;         // glTF node index of the parent, -1 at the scene root
    vec3 t{0.0f};            // rest local translation
    quat r{1, 0, 0, 0};      // rest local rotation
    vec3 s{1.0f};            // rest local scale
    mat4 world{1.0f};        // rest world matrix
};

// The skinned mesh, as glTF skins it: positions in the skeleton's space at bind time (a vertex
// moves by world(joint) * inverseBind(joint)); joints index skinJoints; triangles only.
struct CharacterMesh {
    std::vector<vec3> positions, normals;  // normals empty or one per vertex
    std::vector<uint32_t> indices;
    std::vector<std::array<int, 4>> joints;
    std::vector<std::array<float, 4>> weights;
};

struct Character {
    std::vector<CharacterNode> nodes;              // all glTF nodes, glTF order
    std::vector<int> order;                        // nodes, parents before children
    std::vector<int> skinJoints;                   // first skin's joints (node indices)
    std::vector<mat4> inverseBind;                 // per skin joint (identity when absent)
    std::array<int, kNumJoints> smplToNode{};      // node driving each SMPL joint, -1 = none
    std::string kind;                              // mapping kind: "mixamo", "cc", "generic", ...
    int skinnedPrimitives = 0;                     // primitives with JOINTS_0 + WEIGHTS_0
    std::vector<std::string> warnings;
    std::shared_ptr<const tinygltf::Model> model;  // the glb as read, for writing back (null for BVH characters)
    std::vector<std::vector<vec3>> endSites;       // per node: a BVH character's End Site offsets (file units)
    std::string format;                            // "glb", "fbx" or "bvh": where the character came from
    CharacterMesh mesh;                            // the skinned primitives (empty for BVH characters)
    int hips() const { return smplToNode[Pelvis]; }
};

// Errors (one line): unreadable glb, no skin, no skinned mesh, skeleton not humanoid / no hips.
Result<Character> readCharacterGlb(const std::filesystem::path& path);
Result<Character> readCharacterGlbFromMemory(std::span<const uint8_t> bytes);
// A BVH skeleton as a character (skeleton only, no mesh): its joints with their OFFSETs (zero
// rotations = its rest pose, in the file's units), moved up so the lowest joint or End Site of the
// rest pose is on y = 0; Y up expected. The frames in the file are ignored.
Result<Character> readCharacterBvhText(std::string_view text);
// An FBX character read with assimp (character_fbx.cpp; "FBX characters need assimp" when built
// without it): its node tree (assimp's pivot helpers folded), the first skinned mesh's bones
// (with the bones' offset matrices as inverse binds) and every mesh skinned by those bones,
// converted to metres and Y up from the file's UnitScaleFactor and axis settings.
Result<Character> readCharacterFbx(const std::filesystem::path& path);
bool characterFbxSupported();
// By extension: .glb, .fbx or .bvh.
Result<Character> readCharacter(const std::filesystem::path& path);
// Fills world rest matrices from the nodes' TRS (along `order`) and maps `skinJoints` onto SMPL.
Status mapCharacter(Character& c);

struct CharacterAnimation {
    float fps = kDefaultFps;
    float legRatio = 1.0f;                   // character hip height / ours
    int ikLegs = 0;                          // legs solved by foot IK (0-2)
    std::vector<int> nodes;                  // animated (mapped) nodes
    std::vector<std::vector<quat>> local;    // [node k][frame] local rotations
    std::vector<vec3> hipsLocal;             // [frame] hips node local translation
};

// footIk false: no leg IK (for comparison; the export always uses it).
Result<CharacterAnimation> retargetToCharacter(const Motion& m, const Character& c, bool footIk = true);
// The character's glb with the animation (see header comment).
Result<std::vector<uint8_t>> characterGlbBytes(const Character& c, const CharacterAnimation& a);
// The animation as BVH on the character's skeleton (its skin joints, names as in the file): offsets
// = world rest deltas (a BVH character's own OFFSETs), rotations relative to the rest world
// rotations, ZXY; position channels on the joints from the top down to the hips; End Sites from a
// BVH character, else each leaf bone continued by a quarter of its length. Units: the character's.
Result<std::string> characterBvhText(const Character& c, const CharacterAnimation& a);
// World matrices of all nodes at one frame of the animation (rest TRS for unanimated nodes).
std::vector<mat4> characterWorldMatrices(const Character& c, const CharacterAnimation& a, int frame);
// The character's mesh skinned by those matrices (linear blend, as glTF and FBX define it).
std::vector<vec3> skinCharacterMesh(const Character& c, const std::vector<mat4>& world);
// The animation as binary FBX with the character's own mesh and skin (core/io/fbx_writer's rig
// encoder): every skin joint and its ancestors as LimbNodes (non-joint ancestors as Nulls), rest
// TRS as Lcl properties, clusters binding with the skin's inverse bind matrices, metres
// (UnitScaleFactor 100), Y up. Needs a character with a mesh (glb or fbx).
Result<std::vector<uint8_t>> characterFbxBytes(const Character& c, const CharacterAnimation& a);
// retargetToCharacter + characterGlbBytes, written via a temporary sibling + rename.
Status writeCharacterGlb(const Motion& m, const Character& c, const std::filesystem::path& out);
// By the output's extension: .glb (a glb character: its mesh and skin), .fbx (a glb or fbx
// character: its mesh and skin) or .bvh (any character).
Status writeCharacterFile(const Motion& m, const Character& c, const std::filesystem::path& out);

}  // namespace mar
