// The timeline composer (DESIGN §4.3-4.5): clips on lanes -> one baked Motion.
//
// - Within a lane, clips run in order; each is generated from the previous clip's end pose on
//   that lane (past conditioning, canonical frame: heading and ground position removed) and
//   placed where the body actually is at its start (TEACH alignment in position and heading).
// - Across lanes, the timeline is cut at every clip boundary; in each piece the base is the
//   active clip with legs or root (else the one with most parts) and owns every part, the others
//   take their parts in decreasing part count, so fewer parts wins a conflict (SINC/STMC).
//   Conflicts are reported with the clip that lost, the parts and the time span.
// - Handovers: when a part changes owner, a clip that directly follows its lane predecessor
//   gets the TEACH Slerp transition (transitionIn), any other handover a crossfade over the
//   clip's blend overlap (at least 0.2 s: a cut between unrelated poses pops), centred on the
//   boundary; both sides of a fade keep their placement at the boundary and overlapping fades
//   chain, so no handover moves the body faster than it moves. Parts nobody owns continue the
//   last pose.
// - Post-process: foot locking (two-bone IK) during contacts and ground contact, over the whole
//   motion, so blend boundaries add no foot sliding.
// - Deterministic for a given document; generated clips are cached by content (prompt, seed,
//   timing, parts, edits, the model's cache key, an imported source's content hash, and the
//   conditioning pose's bytes), so changing one clip regenerates only it and the clips after it
//   on its lane whose start pose changed; moving a clip in time regenerates nothing.
// - Incremental: the raw pass resumes at the first frame whose owners changed, and the finishing
//   stages (compose/finish.h) recompute only the frames a change reaches; the result is
//   bit-identical to a fresh composer's.
#pragma once
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/compose/finish.h"
#include "core/model/motion_model.h"
#include "core/rig/ground_frame.h"
#include "core/timeline/document.h"

namespace mar::timeline {

struct ClipResult {
    ClipId clip = kNoId;
    bool ok = false;                  // generated (possibly as a fallback)
    bool fallback = false;            // the prompt was not understood: neutral idle
    std::string error;                // why generation failed (ok = false)
    std::vector<std::string> unused;  // prompt words that did not contribute
    std::vector<std::string> notes;
    PartSet parts = 0;                // parts it asked for
    std::string model;                // the model(s) that made it ("procedural", "mocap+procedural"; "" imported)
    int firstFrame = 0, endFrame = 0; // [first, end) in the composed motion
    bool cached = false;              // served from the cache this time
};

struct ComposeConflict {
    ClipId winner = kNoId, loser = kNoId;
    PartSet parts = 0;
    double start = 0, end = 0;        // seconds
};

struct Composition {
    Motion motion;                                   // 30 fps, at least one frame
    std::vector<std::array<ClipId, kNumParts>> owner;  // per frame: clip driving each part (kNoId = held)
    std::vector<ClipResult> clips;                   // one per clip that took part
    std::vector<ComposeConflict> conflicts;
    std::vector<int> boundaries;                     // frames where a clip starts (for metrics)
    int generated = 0, reused = 0;                   // cache statistics of this call
    int rawFrom = 0;                                 // first frame the raw pass recomputed (N: none)
    int handoverFrom = 0;                            // first frame the handover pass recomputed
    int relocked = 0;                                // frames the foot-lock stage recomputed
    const ClipResult* result(ClipId id) const;
};

struct ComposeOptions {
    bool footLock = true;
    bool groundClamp = true;
    bool operator==(const ComposeOptions&) const = default;
};

// Holds the generation cache between calls (an explicit context object; one per worker) and the
// motion models clips choose from by name (Clip::model; "" = the set's default).
class Composer {
public:
    Composer();                                      // the built-in models (models::defaultModels, shared)
    explicit Composer(model::ModelSet models);
    const model::ModelSet& models() const { return models_; }
    // Swaps the models (a user's motion library); everything generated before is dropped.
    void setModels(model::ModelSet models) {
        models_ = std::move(models);
        clearCache();
    }
    Composition compose(const Document& doc, const ComposeOptions& opt = {});
    size_t cacheSize() const { return cache_.size(); }
    void clearCache() {
        cache_.clear();
        last_.reset();
        finish_.clear();
        raw_ = {};
    }
    // Drops entries not used by the last compose() (called automatically past a size limit).
    void trimCache();

private:
    struct Entry {
        Motion motion;                // canonical: starts at the origin facing +Z
        PartSet parts = 0;
        std::vector<float> floor;     // rig::ownGround of motion: its own ground (stairs down), empty = y 0
        bool fallback = false;
        std::vector<std::string> unused, notes;
        std::string error;
        std::string model;
        uint64_t lastUse = 0;
    };
    static uint64_t clipKey(const Clip& c, const model::MotionModel* m, int frames, double speed, int repeat, uint64_t startKey);
    Entry generateEntry(const Clip& c, const model::MotionModel* m, int frames, double speed, int repeat,
                        const std::optional<Pose>& prevEnd) const;
    Composition composeFresh(const Document& doc, const ComposeOptions& opt);
    model::ModelSet models_;
    std::map<uint64_t, Entry> cache_;
    // The last call's input and result: an unchanged document (the editor recomposes every frame
    // it is asked to) returns the previous composition without touching a frame.
    struct Last {
        Document doc;
        ComposeOptions opt;
        Composition result;
    };
    std::optional<Last> last_;
    // The last call's raw frames (before handovers), per-frame owner identities and each placed
    // clip's anchors, by identity: the next call resumes the raw pass where they differ.
    // One handover of one part at frame b (step 4 of composeFresh): it reads and writes frames [lo, hi).
    struct Handover {
        int part = 0, b = 0, from = -1, to = -1;  // owners as indices into the placed clips
        bool teach = false;                       // TEACH Slerp (len frames) or crossfade (len frames a side)
        int len = 0, lo = 0, hi = 0;
        uint64_t key = 0;                         // part, frame, owners' identities, len, window
    };
    struct RawState {
        bool valid = false;
        std::vector<Pose> raw;
        std::vector<std::array<uint64_t, kNumParts>> owners;
        std::unordered_map<uint64_t, std::vector<std::pair<int, rig::GroundFrame>>> anchors;
        std::vector<Handover> handovers;            // in the order they ran
        std::unordered_map<uint64_t, int> gapHalf;  // each crossfade's gap width, by handover key
    };
    RawState raw_;
    compose::IncrementalFinish finish_;  // the last call's finishing stages (compose/finish.h)
    uint64_t tick_ = 0;
};

// Parts a clip drives: its override, or the union of its prompt's actions' parts.
PartSet clipParts(const Clip& c);
// "Bake to keys": the motion clip `id` plays, composed alone (the other clips left out, its
// lane unmuted), over its span [firstFrame, endFrame) of that composition, with its parts.
struct BakedClip {
    Motion motion;
    PartSet parts = 0;
};
Result<BakedClip> bakeClip(const Document& doc, ClipId id, Composer& composer);

// The length a prompt's motion has unsqueezed: per plan step the longest action's natural
// duration (explicit durations as asked), summed; the model is the clip's ("" = the default).
// New clips in the editor get this duration. 0 when the prompt is blank.
double naturalDuration(const std::string& prompt, const std::string& model = "");

}  // namespace mar::timeline
