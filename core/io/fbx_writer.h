// Binary FBX 7.4 export of a motion on a skinned body (DESIGN §4.7), written by Marionette itself.
// The file holds the body mesh (Geometry + Model "Mesh", one Material), one LimbNode Model per SMPL
// joint (named as jointName(), rest offsets of the BODY's skeleton as Lcl Translation), a Skin with
// one Cluster per joint (Transform = inverse(bone bind) x mesh matrix, TransformLink = bone bind,
// TransformAssociateModel = identity: bone-space storage as Blender writes and reads it, so
// TransformLink x Transform is the mesh's bind matrix), a BindPose, and one take ("Take 001") with an "R" curve node per joint
// and a "T" curve node on the pelvis.
// Conventions: Y up, front +Z, centimetres (UnitScaleFactor 1), key times in FBX ticks
// (46186158000 per second) at the motion's fps. Rotations are Euler angles in degrees in FBX's
// default order eEulerXYZ: R = Rz * Ry * Rx on column vectors (X applied first), unwrapped to be
// continuous along time. The body is posed as the viewer poses it: the motion's local rotations,
// and its root path shifted by the difference of the two skeletons' pelvis rest positions.
#pragma once
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/body/body_mesh.h"
#include "core/motion/motion.h"

namespace mar {

constexpr int64_t kFbxTicksPerSecond = 46186158000LL;

// Euler angles (degrees, X Y Z) with R = Rz * Ry * Rx. `near` (degrees) picks, among the
// equivalent triples, the one closest to it (angles may leave [-180, 180] to stay continuous).
vec3 fbxEulerXYZ(const quat& q, const vec3& near = vec3(0.0f));
// The rotation those angles mean (inverse of fbxEulerXYZ).
quat fromFbxEulerXYZ(const vec3& deg);

// Any skinned rig as FBX (the body above and the user's character, core/io/character): bones
// parents first, each with its rest local TRS (Lcl properties) and, for limbs with a cluster, its
// bind world matrix; one mesh at the identity with up to 4 weights per vertex; one take with an
// "R" curve per animated bone and a "T" curve on one bone. Lengths are in file units:
// unitScaleFactor is centimetres per unit (1: cm, 100: m).
struct FbxBone {
    std::string name;
    int parent = -1;         // index into bones, -1 at the scene root
    bool limb = true;        // LimbNode (a bone) or Null (a plain transform above the skeleton)
    bool cluster = true;     // limb with a skin cluster (bind below)
    vec3 t{0.0f};
    quat r{1, 0, 0, 0};
    vec3 s{1.0f};
    mat4 bind{1.0f};         // world matrix at bind time
    mat4 bindInverse{1.0f};  // its inverse (given, so exact inverses stay exact)
};
struct FbxRig {
    std::vector<FbxBone> bones;
    std::string meshName = "Body";
    std::vector<vec3> positions, normals;  // normals empty or one per vertex
    double positionScale = 1.0;            // positions are multiplied by it (in double) when written
    std::vector<uint32_t> indices;         // triangles
    std::vector<std::array<int, 4>> vertexBones;  // bone indices (-1 unused)
    std::vector<std::array<float, 4>> vertexWeights;
    double unitScaleFactor = 1.0;
    float fps = 30.0f;
    int frames = 0;
    std::vector<int> rotBones;                // animated bones
    std::vector<std::vector<quat>> rot;       // [rotBones k][frame] local rotations
    int transBone = 0;                        // bone with the translation curve
    std::vector<vec3> trans;                  // [frame] its local translation
};
Result<std::vector<uint8_t>> fbxRigBytes(const FbxRig& rig);

// Validates the motion and the body, then encodes the file in memory.
Result<std::vector<uint8_t>> fbxBytes(const Motion& m, const BodyMesh& body);
Status writeFbx(const Motion& m, const BodyMesh& body, const std::filesystem::path& out);

}  // namespace mar
