// The editable timeline document (DESIGN §6): lanes, clips and each clip's version tree.
// Plain data with stable integer ids; the composer (timeline/composer.h) turns it into one
// baked Motion, and every change goes through a Command (timeline/commands.h) for undo/redo.
// Units: seconds for times and durations; parts as PartSet bit masks.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/motion/motion.h"
#include "core/motion/motion_ref.h"
#include "core/plan/action_plan.h"

namespace mar::timeline {

using LaneId = int64_t;
using ClipId = int64_t;
using VersionId = int64_t;
constexpr int64_t kNoId = -1;

struct Lane {
    LaneId id = kNoId;
    std::string name;
    uint32_t color = 0x4C8BF5FFu;   // RGBA
    bool mute = false;
    bool solo = false;
    bool locked = false;            // the editor makes no changes to the lane's clips
    int order = 0;                  // display order, top to bottom
    bool operator==(const Lane&) const = default;
};

// One version of a clip: the root version comes from the prompt (or an imported source motion);
// every text edit makes a child whose parent is the version it edited.
struct Version {
    VersionId id = kNoId;
    VersionId parent = kNoId;       // kNoId for the root
    std::string editText;           // empty for the root
    float editStrength = 1.0f;      // 0..2: how far the edit moves from its parent
    MotionRef source;               // an imported motion (root versions of "source" clips); empty = generated
    // The prompt this version was generated from when it starts over from a new prompt (a
    // "re-prompt": its edit chain ends here, its parent's edits are not applied); on the root,
    // the prompt before the first re-prompt. Empty = the clip's prompt (older documents).
    std::string prompt;
    bool operator==(const Version&) const = default;  // sources compare by content hash
};

// What a clip's parts do after the clip ends, until the next clip on its lane starts (or the
// timeline ends): Auto = HoldLast on the first (base) lane, None elsewhere; HoldLast keeps the
// clip's last pose, so a clip ending under a continuing overlay does not pop to another pose;
// None hands its parts over to whatever else plays then (or holds what is there).
enum class Extend { Auto, None, HoldLast };
const char* extendName(Extend e);             // "auto", "none", "hold"
std::optional<Extend> extendFromName(const std::string& s);

// What a clip's parts do before the clip starts, from the end of the previous clip on its lane
// (or the timeline start): Auto = HoldFirst when it is its lane's first clip and a clip on
// another lane starts earlier (the body is already moving, so its parts must not pop in at the
// start), None otherwise; HoldFirst keeps the clip's first pose where nothing else plays its
// parts; None leaves them to whatever is there.
enum class ExtendBefore { Auto, None, HoldFirst };
const char* extendBeforeName(ExtendBefore e);  // "auto", "none", "hold"
std::optional<ExtendBefore> extendBeforeFromName(const std::string& s);

struct Clip {
    ClipId id = kNoId;
    LaneId lane = kNoId;
    double start = 0.0;             // seconds from the timeline start, >= 0
    double duration = 3.0;          // seconds, > 0
    std::string prompt;
    std::string name;                      // a name the animator gave it ("" = "Clip N · prompt")
    std::string model;                     // motion model id ("auto", "procedural", ...); "" = the composer's default
    std::optional<PartSet> partsOverride;  // none = parts from the text
    uint32_t seed = 1;
    double transitionIn = 8.0 / 30.0;      // TEACH Slerp transition length, seconds
    double blendOverlap = 0.5;             // SINC/STMC crossfade per part, seconds
    double speed = 1.0;                    // playback speed multiplier of the generated motion
    int repeat = 1;                        // the action repeated this many times within the clip
    bool mute = false;
    Extend extend = Extend::Auto;          // after the clip's end (see Extend)
    ExtendBefore extendBefore = ExtendBefore::Auto;  // before its start (see ExtendBefore)
    std::vector<Version> versions;         // versions[0] is the root
    VersionId currentVersion = kNoId;
    double end() const { return start + duration; }
    const Version* version(VersionId v) const;
    const Version* current() const { return version(currentVersion); }
    // The prompt version v is generated from: the nearest recorded prompt on its way to the
    // root, else the clip's prompt.
    const std::string& promptOf(VersionId v) const;
    bool operator==(const Clip&) const = default;
};

// A named point in time on the timeline ruler (a beat, a cue); no effect on the motion.
struct Marker {
    double time = 0.0;              // seconds, >= 0
    std::string name;
    bool operator==(const Marker&) const = default;
};


struct Document {
    std::string name = "untitled";
    double fps = 30.0;
    std::vector<Lane> lanes;
    std::vector<Clip> clips;
    std::vector<Marker> markers;    // sorted by time
    // Playback range (in/out, seconds; < 0 = unset): playing loops inside it when both are set.
    double rangeIn = -1, rangeOut = -1;
    int64_t nextId = 1;             // ids are never reused within a document

    int64_t newId() { return nextId++; }
    Lane* lane(LaneId id);
    const Lane* lane(LaneId id) const;
    Clip* clip(ClipId id);
    const Clip* clip(ClipId id) const;
    // Clips on a lane sorted by start time.
    std::vector<const Clip*> clipsOnLane(LaneId id) const;
    double duration() const;        // end of the last clip (0 when empty)
    bool operator==(const Document&) const = default;
};

// Distinct lane colours: the first colour of a fixed palette (blue, orange, green, violet, ...)
// that no lane of `d` uses yet, cycling once all are taken. New lanes get it.
uint32_t nextLaneColor(const Document& d);

// Helpers that build valid objects (ids assigned from the document).
Lane& addLane(Document& d, const std::string& name);
Clip& addClip(Document& d, LaneId lane, double start, double duration, const std::string& prompt);

}  // namespace mar::timeline
