// BVH motion capture files: a general reader (any skeleton), Marionette's writer, and the
// conversion between BVH clips on the SMPL skeleton and Motion.
//
// Conventions (DESIGN §4.7), shared by reader and writer:
// - OFFSETs are rest offsets from the parent; zero rotation is the rest pose.
// - Rotation channels are degrees and compose in the listed order: for "Zrotation Xrotation
//   Yrotation", R = Rz * Rx * Ry (each about the joint's local, parent-aligned axes).
// - Position channels, where a joint has them, REPLACE that joint's OFFSET as its translation in
//   the parent frame (axes without a channel keep the OFFSET value). This is how Blender and
//   MotionBuilder read them, so the root's position channels are the pelvis' world position.
//
// Export: ROOT pelvis with OFFSET = rest pelvis position and 6 channels, position channels =
// Pose.root (both times unitScale); every other SMPL joint nested per SMPL parents with its rest
// offset and 3 rotation channels; End Sites on head (0.2 m up), feet and hands (bone continued by
// 0.1 m). Importing our own export gives back the same joint positions (to ~1e-6 m).
#pragma once
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/motion/motion.h"
#include "core/util/result.h"

namespace mar {

// ---- reading: general BVH ---------------------------------------------------------------------

enum class BvhChannel : int { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };
const char* bvhChannelName(BvhChannel c);
inline bool isRotation(BvhChannel c) { return static_cast<int>(c) >= 3; }
inline int channelAxis(BvhChannel c) { return static_cast<int>(c) % 3; }  // 0 = X, 1 = Y, 2 = Z

struct BvhJoint {
    std::string name;                  // as written (may contain spaces)
    int parent = -1;                   // index into BvhSkeletonData::joints; parents precede children
    vec3 offset{0.0f};                 // rest offset from the parent, file units
    std::vector<BvhChannel> channels;  // 0..6 distinct channels, in file order
    int firstChannel = 0;              // index of channels[0] within a frame's values
    std::vector<vec3> endSites;        // End Site offsets below this joint, file units
};

struct BvhSkeletonData {
    std::vector<BvhJoint> joints;      // depth-first file order
    int numChannels = 0;               // values per frame
    // Index of the joint whose name matches case-insensitively, or -1.
    int find(std::string_view name) const;
    // World rest positions (sum of offsets), file units.
    std::vector<vec3> restPositions() const;
};

struct BvhClip {
    BvhSkeletonData skel;
    float frameTime = 1.0f / kDefaultFps;      // seconds, > 0
    std::vector<std::vector<float>> channels;  // [frame][numChannels], file units and degrees
    int numFrames() const { return static_cast<int>(channels.size()); }
    // 1 / frameTime, snapped to the nearest integer when within 0.02 % (0.0333333 -> 30).
    float fps() const;
};

constexpr int kBvhMaxFrames = 10'000'000;
constexpr int kBvhMaxJoints = 10'000;

// Parses any BVH: CRLF/LF, tabs, case-insensitive keywords, End Sites, several ROOTs, 0..6
// channels per joint in any order. Errors name the line ("BVH line 12: ..."). "Frames: 0" is
// accepted (a skeleton-only file); a frame line with too few or too many values, missing frames,
// extra data, NaN/inf or absurd counts are errors.
Result<BvhClip> parseBvh(std::string_view text);

// Local rotation of joint j in one frame (composition of its rotation channels, identity if none).
quat bvhJointRotation(const BvhClip& clip, int frame, int joint);
// Local translation of joint j in one frame: OFFSET, with position channels replacing their axes.
vec3 bvhJointTranslation(const BvhClip& clip, int frame, int joint);

// ---- Euler helpers (degrees) ------------------------------------------------------------------

// Rotation order as axis indices, from "ZXY" (any case, any permutation of X, Y and Z).
std::optional<std::array<int, 3>> parseRotationOrder(std::string_view order);
// R = R_order[0](a[0]) * R_order[1](a[1]) * R_order[2](a[2]), angles in degrees.
quat eulerDegreesToQuat(const vec3& anglesDeg, const std::array<int, 3>& order);
// Inverse of eulerDegreesToQuat: the middle angle is in [-90, 90]; at gimbal lock (middle angle
// ±90) the last angle is 0. Computed in double precision.
vec3 quatToEulerDegrees(const quat& q, const std::array<int, 3>& order);

// ---- SMPL skeleton <-> Motion -----------------------------------------------------------------

struct BvhImportOptions {
    // File units per metre: 1 = metres, 100 = centimetres. 0 = detect from the rest height
    // (joint extent above 10 units -> centimetres, above 500 -> millimetres, else metres).
    float unitScale = 0.0f;
    float targetFps = kDefaultFps;  // resampled by time (slerp) when the file's rate differs; 0 keeps it
};

// Converts a clip whose joints carry the 24 SMPL names (case-insensitive, any file order, extra
// leaf joints ignored) with SMPL parents. The pelvis' world transform (including any ancestors
// above it in the file) gives Pose.root and rot[0]; position channels on other joints are ignored
// because the SMPL skeleton has fixed bone lengths. Foreign skeletons (CMU, Bandai, Mixamo)
// give "BVH skeleton is not the SMPL skeleton (missing joint X); retargeting ... not supported yet".
Result<Motion> bvhToMotion(const BvhClip& clip, const BvhImportOptions& opt = {});
Result<Motion> readBvh(const std::filesystem::path& path, const BvhImportOptions& opt = {});

struct BvhExportOptions {
    std::string rotationOrder = "ZXY";  // any permutation of XYZ, case-insensitive
    float unitScale = 1.0f;             // file units per metre: 1 = metres, 100 = centimetres; in (0, 1e4]
    Status validate() const;
};

// Fails on invalid options or a motion that does not pass Motion::validate().
Result<std::string> motionToBvh(const Motion& m, const BvhExportOptions& opt = {});
// Writes atomically (temp file in the same folder + rename).
Status writeBvh(const Motion& m, const std::filesystem::path& path, const BvhExportOptions& opt = {});

}  // namespace mar
