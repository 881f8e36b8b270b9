#include "core/io/motion_file.h"

#include <algorithm>
#include <cctype>

#include "core/body/mannequin.h"
#include "core/io/amass_npz.h"
#include "core/io/asf_amc.h"
#include "core/io/bvh.h"
#include "core/io/bvh_retarget.h"
#include "core/io/gltf_export.h"
#include "core/io/gltf_import.h"
#include "core/io/fbx_writer.h"
#include "core/io/motion_json.h"

namespace mar {

std::string fileExtension(const std::filesystem::path& p) {
    std::string e = p.extension().string();
    if (!e.empty() && e[0] == '.') e.erase(0, 1);
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return e;
}

Result<Motion> readMotionFile(const std::filesystem::path& path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) return Result<Motion>::error(Code::Io, "no such file: " + path.string());
    if (std::filesystem::is_directory(path, ec)) return Result<Motion>::error(Code::Io, path.string() + " is a directory, not a motion file");
    std::string ext = fileExtension(path);
    if (ext == "json") return readMotionJson(path);
    if (ext == "bvh") return importBvhFile(path);  // our skeleton, or retargeted from CMU/Mixamo/...
    if (ext == "amc") return importAsfAmc(path);  // skeleton: the .asf beside it, retargeted like a CMU BVH
    if (ext == "glb" || ext == "gltf") return readGlb(path);
    if (ext == "npz") return readAmassNpz(path);
    if (ext == "asf") return Result<Motion>::error(Code::InvalidArgument, path.string() + " is an ASF skeleton without motion; read the .amc beside it");
    return Result<Motion>::error(Code::Unsupported, "cannot read motion from '" + path.string() + "': unsupported extension (use .json, .bvh, .amc, .glb or .npz)");
}

Status writeMotionFile(const Motion& m, const std::filesystem::path& path) {
    std::string ext = fileExtension(path);
    if (ext == "json") return writeMotionJson(m, path, -1);
    if (ext == "bvh") return writeBvh(m, path);
    if (ext == "glb") return writeGlb(m, buildMannequin(m.skeleton), path);  // the mannequin body on the motion's skeleton
    if (ext == "npz") return writeAmassNpz(m, path);
    if (ext == "fbx") return writeFbx(m, buildMannequin(m.skeleton), path);  // the motion on the mannequin, skinned
    return Status::error(Code::Unsupported, "cannot write motion to '" + path.string() + "': unsupported extension (use .json, .bvh, .glb, .fbx or .npz)");
}

}  // namespace mar
