// Acclaim ASF (skeleton) / AMC (motion) files, the CMU motion capture database's native format.
// They are converted into a BvhClip (one joint per ASF bone, placed at the bone's start, local
// rotations as Euler channels) so they go through the same retargeting onto SMPL as foreign BVH
// files (core/io/bvh_retarget.h).
//
// Conventions (Acclaim, as CMU's files and the common readers use them):
// - Bone `direction` (unit, world axes of the rest pose) times `length` is the bone vector; a
//   bone starts where its parent ends (bones below the root start at the root position).
// - `axis ax ay az XYZ` gives the bone's frame C; an order "XYZ" means X is applied first:
//   C = Rz(az) Ry(ay) Rx(ax). AMC values of a bone are rotations about C's axes, applied in the
//   order the `dof` line lists them: M = R_last ... R_first. The local rotation relative to the
//   parent in world axes is L = C M C^-1, and the bone's global rotation is G = G_parent L.
// - The root: `order` lists its AMC values (TX TY TZ RX RY RZ), `axis` + `orientation` give C,
//   TX TY TZ are its world position (replacing `position`).
// - `:units length f` means f file units per inch (CMU: 0.45, so 1 unit = 0.0254/0.45 m);
//   `angle deg|rad` applies to the ASF's axis/orientation/limits; AMC values are in the AMC's
//   `:DEGREES` / `:RADIANS` (the ASF's unit when neither is given).
// - Translation (tx ty tz) and length (l) dofs of non-root bones are read but not applied.
#pragma once
#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/io/bvh.h"
#include "core/io/bvh_retarget.h"
#include "core/motion/motion.h"
#include "core/util/result.h"

namespace mar {

enum class AsfDof : int { RX, RY, RZ, TX, TY, TZ, L };

struct AsfBone {
    std::string name;
    int parent = -1;                  // index into AsfSkeleton::bones; -1 only for the root
    vec3 direction{0.0f};             // unit (zero for a zero-length bone)
    float length = 0.0f;              // file units
    vec3 axisDeg{0.0f};               // bone frame angles, degrees
    std::array<int, 3> axisOrder{0, 1, 2};  // application order of axisDeg (X first for "XYZ")
    std::vector<AsfDof> dofs;         // order of the values on the bone's AMC lines
    std::vector<std::pair<float, float>> limits;  // one per dof when given (may be +-inf)
};

struct AsfSkeleton {
    std::string name;
    float mass = 1.0f;
    float lengthPerInch = 0.0f;       // `:units length`; 0 = not given (lengths left in file units)
    bool degrees = true;              // `:units angle`
    std::vector<AsfBone> bones;       // bones[0] is the root; parents precede children
    vec3 rootPosition{0.0f};          // file units
    int find(std::string_view name) const;  // case-insensitive, -1 when absent
    // Metres per file unit from `length` (0.0254 / length), or 1 when the ASF gave none.
    float metresPerUnit() const { return lengthPerInch > 0.0f ? 0.0254f / lengthPerInch : 1.0f; }
};

struct AmcMotion {
    std::vector<int> firstValue;               // per bone: index of its first value in a frame
    int valuesPerFrame = 0;
    std::vector<std::vector<float>> frames;    // [frame][valuesPerFrame]; rotations in degrees, missing bones 0
    std::vector<int> frameNumbers;             // as written in the file
    int numFrames() const { return static_cast<int>(frames.size()); }
};

constexpr int kAsfMaxBones = 10'000;
constexpr int kAmcMaxFrames = 10'000'000;

// Errors name the line ("ASF line 12: ..."). Tolerates '#' comments, unknown ':keyword' lines and
// sections, CRLF, tabs and trailing spaces. Rejects NaN, |values| > 1e7, unknown dofs, duplicate
// bones, a missing or inconsistent :hierarchy (unknown bones, two parents, cycles, bones not
// connected to the root).
Result<AsfSkeleton> parseAsf(std::string_view text);
// Rejects unknown bones, dof count mismatches, a bone twice in one frame, frame numbers that do
// not increase, NaN and huge values, and files without frames.
Result<AmcMotion> parseAmc(std::string_view text, const AsfSkeleton& skel);

// The BVH-like clip: joints named as the bones (root "root"), metres when the ASF gives a length
// unit, rotation channels ZXY holding L of every bone with rotation dofs, the root also with
// position channels. fps in (0, 1000].
Result<BvhClip> asfAmcToBvhClip(const AsfSkeleton& skel, const AmcMotion& motion, float fps = 120.0f);

struct AsfAmcImportOptions {
    float fps = 120.0f;         // capture rate of the AMC (files do not say; CMU is 120)
    RetargetOptions retarget;   // unitScale 0 = metres when the ASF has a length unit, else detect
};

// The skeleton for an AMC file: the only .asf in its folder, else the one named like the subject
// ("07_03.amc" -> "07.asf", compared as numbers so "7.asf" and "007.asf" match too).
Result<std::filesystem::path> findAsfFor(const std::filesystem::path& amcPath);

// Reads and retargets onto SMPL; `asfPath` empty = findAsfFor(amcPath).
Result<Motion> importAsfAmc(const std::filesystem::path& amcPath, const std::filesystem::path& asfPath = {},
                            const AsfAmcImportOptions& opt = {}, RetargetReport* report = nullptr);

}  // namespace mar
