// Reading and writing motions by file extension (.json motion, .bvh). Later formats (glTF,
// FBX, AMASS npz) register here too, so every command picks the format the same way.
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
