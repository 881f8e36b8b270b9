// Motion JSON (DESIGN §8): the interchange file that tools and scripts read and write.
//
// Layout (format_version 1):
//   {"format":"marionette-motion", "format_version":1, "fps":30,
//    "joint_names":[24 SMPL names, in SMPL order], "parents":[24 parent indices, -1 for pelvis],
//    "offsets":[[x,y,z] x 24]          rest offsets from the parent, metres (offsets[0] = rest pelvis),
//    "frames":N,
//    "root_translation":[[x,y,z] x N]  pelvis world position, metres, Y up,
//    "rotations":[[[x,y,z,w] x 24] x N] local joint rotations (rotations[f][0] = global pelvis),
//    "positions":[[[x,y,z] x 24] x N]  world joint positions (derived by FK; ignored on reading),
//    "contacts":[[left,right] x N]     foot contact flags, only when the motion has them}
//
// Reading contract: "fps", "joint_names", "frames", "root_translation" and "rotations" are
// required; "format", "format_version", "parents", "offsets" and "contacts" are checked when
// present ("offsets" absent = the default skeleton); unknown fields are ignored. Quaternions that
// are zero or not finite, or whose norm is off by more than 10 %, are rejected; smaller
// deviations (rounding by other tools) are renormalised. Quaternion signs are kept as written.
// Every error is one line naming the field and index, e.g. "rotations[3][7]: ...".
#pragma once
#include <filesystem>
#include <string>
#include <string_view>

#include "core/motion/motion.h"
#include "core/util/result.h"

namespace mar {

constexpr int kMotionJsonVersion = 1;
constexpr int kMotionJsonMaxFrames = 10'000'000;

// Serialises a motion. indent < 0: one compact line; indent >= 0: one field (and one frame per
// array line) per line, indented by `indent` spaces. Non-finite numbers are written as null (run
// Motion::validate() first if that matters; writeMotionJson does).
std::string motionToJson(const Motion& m, int indent = -1);
// Validates the motion, then writes it atomically (temp file in the same folder + rename).
Status writeMotionJson(const Motion& m, const std::filesystem::path& path, int indent = -1);

Result<Motion> motionFromJson(std::string_view text);
Result<Motion> readMotionJson(const std::filesystem::path& path);

}  // namespace mar
