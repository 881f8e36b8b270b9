// Reading and writing motions by file extension, so every command picks the format the same
// way: .json (motion JSON), .bvh (our skeleton, or foreign skeletons retargeted on read), .glb
// (skinned mannequin + animation), .fbx (binary 7.4, write only), .npz (AMASS, Z up), .amc
// (Acclaim motion with the .asf skeleton found beside it, 120 fps, retargeted; read only).
#pragma once
#include <filesystem>
#include <string>

#include "core/motion/motion.h"

namespace mar {

// Lower-case extension without the dot ("json", "bvh"), or "" when there is none.
std::string fileExtension(const std::filesystem::path& p);
Result<Motion> readMotionFile(const std::filesystem::path& path);
Status writeMotionFile(const Motion& m, const std::filesystem::path& path);

}  // namespace mar
