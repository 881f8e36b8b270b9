// The motion database behind the "mocap" model (DESIGN §5b): captured clips retargeted onto
// the default SMPL skeleton at 30 fps, each with a mirrored copy (made at load time), foot
// contacts, labelled segments (catalog action ids) and per-frame motion-matching features.
//
// .mdb file (little endian): "MARMDB\r\n" magic, u32 version (1), u32 index bytes, u32 payload
// bytes, u32 compressed bytes, u64 FNV-1a of index + payload; the index (plain): u32 clips, u32
// segments, per clip u16 name length + name and u32 frames, per segment u32 clip, f32 start and
// end (s), u8 length + action id, i8 side (-1 none, 0 left, 1 right, 2 both), i8 direction (-1
// none, else the enum), u8 quality (0 good, 1 ok, 2 poor, 3 auto: from the trial description);
// then the zlib-compressed payload: per frame the root as 3 x int32 millimetres, 24 x 4 x int16
// quaternion components (w,x,y,z times 32767, w >= 0), u8 contact bits (1 left, 2 right).
// The reader is strict: every size is checked against what is left before allocating.
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/motion/motion.h"
#include "core/plan/action_plan.h"
#include "core/util/result.h"

namespace mar::mocap {

constexpr uint32_t kMdbVersion = 1;
constexpr int kMatchBlock = 16;  // frames per bounding box of the matching search
constexpr int kMatchGroup = 8;   // blocks per group box (kMatchBlock * kMatchGroup frames)
constexpr int kFeatureDim = 27;  // feet pos 6, feet vel 6, hip vel 3, future pos 6, future dir 6
constexpr int kBoxStride = 28;   // floats per block/group box row: kFeatureDim padded to lanes of 4 (pad 0)
// Added to a locomotion match's cost (next to the feature weights, kGroups in database.cpp) when
// the frame's gait label is another gait than the request's: a run prefers frames labelled run or
// jog, a walk frames labelled walk. Of the order of a typical best match's feature cost, so it tips
// a choice between a run and a brisk walk (07_12) of like features, but never forces a frame whose
// feet or trajectory do not fit.
constexpr float kGaitMismatchCost = 1.0f;
enum class Gait : uint8_t { None = 0, Walk = 1, Fast = 2 };  // Fast: run or jog
Gait gaitOf(const std::string& action);

struct Clip {
    std::string name;                       // trial stem ("07_01")
    bool mirrored = false;                  // the left/right mirror of clip `source`
    int source = -1;                        // for mirrored copies: index of the original
    std::vector<Pose> frames;               // 30 fps, on defaultSkeleton()
    std::vector<FootContact> contacts;      // one per frame
    float trimmedS = 0;                     // leading reference frames dropped at build (not stored)
    // Loaded clips motion matching does not search keep their frames packed until played.
    int stored = 0;                         // frames in the file
    std::shared_ptr<const char[]> packed;  // the decompressed payload, shared by all clips
    size_t packedOffset = 0;
    int numFrames() const { return static_cast<int>(frames.size()); }
};

enum class Quality : uint8_t { Good = 0, Ok = 1, Poor = 2, Auto = 3 };

struct Segment {
    int clip = 0;
    float start = 0, end = 0;               // seconds in the clip
    std::string action;                     // catalog id
    std::optional<Side> side;
    std::optional<Direction> direction;
    Quality quality = Quality::Ok;
};

struct Database {
    std::vector<Clip> clips;                // originals first, then (after finalize) their mirrors (frames
                                            // empty until clipFrames() for clips matching never searches)
    std::vector<Segment> segments;
    std::string hash;                       // hex FNV-1a of the stored payload (the model's cache key)

    // Per global frame (clips concatenated): features (normalised, weighted), where it lives, and
    // whether it may be jumped to by locomotion matching (inside a locomotion segment, 1 s of future).
    std::vector<float> features;            // [frame * kFeatureDim + k]
    std::vector<int> frameClip, frameIndex;
    std::vector<int> clipStart;             // first global frame of each clip
    std::vector<uint8_t> matchable;
    std::vector<Gait> frameGait;            // the gait of the locomotion segment holding the frame
    std::vector<float> featureMean, featureScale;  // raw -> normalised: (x - mean) * scale
    // Per block of kMatchBlock global frames: the box (per feature min/max) of its matchable
    // frames, so a search can skip a block whose box is already farther than the best match.
    std::vector<float> blockLo, blockHi;    // [block * kBoxStride + k]
    std::vector<uint8_t> blockAny;          // the block has a matchable frame
    // The same per group of kMatchGroup blocks (the union of their boxes): one test skips them all.
    std::vector<float> groupLo, groupHi;    // [group * kBoxStride + k]
    std::vector<uint8_t> groupAny;
    // The features again, a block's frames side by side per feature (0 past the last frame):
    // a search costs a block's frames together, each with the scalar sum's operations.
    std::vector<float> blockFeatures;       // [(block * kFeatureDim + k) * kMatchBlock + i]
    void computeBlockBounds();              // after features/matchable change (finalize calls it)

    int numOriginals() const;
    int totalFrames() const { return static_cast<int>(frameClip.size()); }
    // Adds the mirrored copies (clips and segments) and computes the features. Idempotent.
    void finalize();
    // Clip i with its frames: clips motion matching does not search are decoded (and their
    // mirrors made) on demand, into `scratch`.
    const Clip& clipFrames(int i, Clip& scratch) const;
    // Seconds of labelled data for an action (originals only; quality poor excluded).
    float secondsOf(const std::string& action) const;
    const float* feature(int globalFrame) const { return &features[static_cast<size_t>(globalFrame) * kFeatureDim]; }
};

// Locomotion ids motion matching drives (the rest are played as labelled segments).
bool isLocomotion(const std::string& action);

// Raw (unnormalised) features of frame f of a clip; `next`/`prev` frames clamp at the ends.
void rawFeatures(const Clip& c, int f, float* out);
// The reflection used for mirrored copies, identical to edit::mirrorMotion: across the vertical
// plane through the first frame's pelvis along its heading; contacts swapped.
Clip mirrorClip(const Clip& c);

std::string serializeDatabase(const Database& db);   // only originals are written
// Finalized; `indexOnly`: clip names and segments only (no frames, mirrors or features; the
// payload is not decompressed, so its checksum is verified by the full read only).
Result<Database> parseDatabase(std::string_view bytes, bool indexOnly = false);
Status writeDatabase(const Database& db, const std::filesystem::path& path);
Result<Database> readDatabase(const std::filesystem::path& path, bool indexOnly = false);

struct BuildOptions {
    std::filesystem::path labels;           // label JSON; empty = none
    std::filesystem::path trials;           // trials.tsv (fps column); empty = DIR/trials.tsv when present
    std::vector<std::string> exclude;       // trial stems held back
    std::function<void(const std::string&)> progress;  // one line per file (optional)
};

struct BuildReport {
    int imported = 0, skipped = 0, excluded = 0, labelled = 0, autoLabelled = 0, droppedFrames = 0;
    std::vector<std::string> warnings;      // "07_03.amc: ..." per failed file
};

// One clip the way the build imports it: at 30 fps (`fps` > 0 overrides the file's rate, e.g.
// from trials.tsv), reference T-pose frames at either end dropped (*leadDropped at the start,
// *dropped in all), positions scaled onto the default skeleton, contacts detected.
Result<Motion> importLibraryClip(const std::filesystem::path& path, float fps = 0, int* leadDropped = nullptr, int* dropped = nullptr);

// trials.tsv (CMU's per-trial table, tab separated, a header naming the columns): by trial stem.
struct TrialInfo { float fps = 0; std::string description; };
std::map<std::string, TrialInfo> readTrials(const std::filesystem::path& path);

// Imports every .bvh, .amc (with its .asf) and AMASS .npz under `dir` (recursive, sorted).
Result<Database> buildDatabase(const std::filesystem::path& dir, const BuildOptions& opt = {}, BuildReport* report = nullptr);

// Parses a label file ("marionette-mocap-labels" v1) into segments for the clips of `db`
// (unknown trials are counted in *unmatched).
Status applyLabels(Database& db, std::string_view json, int* unmatched = nullptr);

}  // namespace mar::mocap
