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

// Validates the motion and the body, then encodes the file in memory.
Result<std::vector<uint8_t>> fbxBytes(const Motion& m, const BodyMesh& body);
Status writeFbx(const Motion& m, const BodyMesh& body, const std::filesystem::path& out);

}  // namespace mar
