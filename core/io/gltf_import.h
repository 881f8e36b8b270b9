// glTF 2.0 import (.glb, or .gltf with embedded data URIs) of a skinned SMPL-like skeleton's
// animation into a Motion (DESIGN §4.7).
//
// The first skin's joints are mapped onto SMPL joints by node name: SMPL names as jointName()
// writes them, case-insensitively, also "L_Hip"/"R_Hip" style and prefixes such as "m_avg_" or
// "armature:" . Missing hand joints (22, 23) stay at rest. Each mapped joint's SMPL parent must be
// its nearest mapped node ancestor. A skin without all 22 body names (Mixamo, Unreal, CC_Base_,
// Rigify, CMU, generic rigs) goes through the BVH retargeter instead (bvh_retarget.h): its joints
// become a clip (offsets = world rest deltas, rotations relative to the rest world rotations,
// position channels where a joint's translation moves), mapped and retargeted onto SMPL in metres
// with the file's placement and facing kept, feet grounded.
//
// Rest pose = the nodes' static transforms (not the inverse bind matrices). Bones may have rest
// rotations (Blender exports do): rotations are re-expressed relative to the rest pose in
// world-aligned joint frames (SMPL convention), so world joint positions are preserved; the
// skeleton offsets are the rest world position differences, the pelvis offset its rest world
// position. Transforms of nodes above the pelvis apply to the root (rotation and translation;
// scale is not supported and rejected).
//
// The first animation is sampled at 30 fps by time from its earliest to its latest key
// (slerp for LINEAR rotations, lerp for translations, STEP holds; CUBICSPLINE keys are sampled
// as LINEAR between their values). Only rotation channels and the pelvis' translation are used;
// scale and other joints' translations are ignored. A file without animation gives one frame
// (the rest pose). Durations above one hour are refused.
//
// Input is untrusted: the file size, GLB header and chunk lengths, every accessor's range
// against its buffer view and buffer, element types, and values (finite) are checked; external
// buffer/image URIs are not followed. Errors are one line naming the problem.
#pragma once
#include <cstdint>
#include <filesystem>
#include <span>

#include "core/motion/motion.h"

namespace mar {

constexpr uint64_t kGltfMaxFileBytes = 1ull << 30;

Result<Motion> readGlb(const std::filesystem::path& path);
Result<Motion> readGlbFromMemory(std::span<const uint8_t> bytes);

}  // namespace mar
