// glTF 2.0 binary (.glb) export of a motion on a skinned body (DESIGN §4.7).
//
// Layout: one node per SMPL joint (named as jointName(), rest local transform = the body
// skeleton's offset, no rest rotation; the pelvis node's translation is the rest pelvis
// position), `skin.joints` in SMPL order, inverse bind matrices = translate(-restPosition)
// (rest globals are pure translations), the skinned mesh node at the scene root with identity
// transform; POSITION (with min/max), NORMAL (unit), JOINTS_0 (unsigned byte, indexes
// skin.joints), WEIGHTS_0 (float, top 4 renormalised), uint32 indices, one PBR material in the
// mannequin colour. One animation: a LINEAR `rotation` channel per joint (x,y,z,w, unit,
// sign-continuous) and a `translation` channel on the pelvis node, over one time accessor in
// seconds (frame / fps). asset.generator = "Marionette".
//
// The body may be bound to a skeleton other than the motion's (mannequin vs an SMPL body):
// the motion's rotations drive the body's skeleton and the root path is shifted by the
// difference in rest pelvis position (as the viewer does), so the file's rest pose and
// animation are consistent with the mesh.
//
// Blender imports key times at time × scene fps (24 by default): set the scene to 30 fps (or
// the motion's rate) before importing, or the keys land on fractional frames.
#pragma once
#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/body/body_mesh.h"
#include "core/motion/motion.h"

namespace mar {

// The complete .glb file in memory. Fails on an invalid motion or body (names the problem).
Result<std::vector<uint8_t>> glbBytes(const Motion& m, const BodyMesh& body);
// Writes glbBytes() to `out` (temporary sibling + rename).
Status writeGlb(const Motion& m, const BodyMesh& body, const std::filesystem::path& out);

}  // namespace mar
