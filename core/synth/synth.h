// The embedded motion model's entry point: one ActionSpec -> one Motion (DESIGN §5).
// The result continues from the start pose (past conditioning): it begins where the body is,
// facing where it faces, holds the start pose on parts the action does not drive, and blends
// the driven parts in. Same request + seed -> the same motion.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/motion/motion.h"
#include "core/rig/rig.h"
#include "core/plan/action_plan.h"

// The procedural model is built on the kinematics toolbox.
namespace mar::synth { using namespace mar::rig; }

namespace mar::synth {

struct SynthRequest {
    ActionSpec spec;
    std::optional<float> duration;         // seconds; default: spec's duration, count-based, or the catalog's
    uint32_t seed = 1;
    std::optional<Pose> start;             // the previous motion's last pose (world); none = neutral stance at the origin
    std::vector<Pose> past;                // up to the last 5 frames before `start` (velocity hints)
    float blendIn = 0.25f;                 // seconds over which driven parts leave the start pose
};

struct SynthOutput {
    Motion motion;                         // 30 fps, contacts filled
    PartSet parts = 0;                     // parts the action drives
    std::vector<std::string> notes;        // e.g. "started sitting: stood up first"
};

// Generator context: canonical frame (start pelvis above the origin, heading 0 = facing +Z).
struct GenContext {
    const ActionSpec& spec;
    const Skeleton& skel;
    Pose start;                            // canonical start pose
    Posture posture;                       // of the start pose
    float duration;                        // seconds
    int frames;                            // round(duration * fps) + 1
    float fps;
    Variation var;
    std::vector<std::string> notes;
    bool onTreads = false;                 // feet stand on stair treads: m.contacts are the stances, kept at their height
    bool belowFloor = false;               // the body goes below the start level (down the stairs): no ground clamp
    float t(int f) const { return f / fps; }
    float u(int f) const { return frames > 1 ? static_cast<float>(f) / (frames - 1) : 0.0f; }
};

// A generator writes ctx.frames poses (canonical frame) and may fill contacts.
using Generator = std::function<void(GenContext&, Motion&)>;

// Known action ids (the catalog's); every id in the catalog has a generator.
const Generator* findGenerator(const std::string& id);
std::vector<std::string> generatorIds();

// Natural duration of an action given its parameters (count, speed, explicit duration).
float defaultDuration(const ActionSpec& spec);

Result<SynthOutput> synthesize(const SynthRequest& req);

// Registration hooks, one per generator family file.
void registerLocomotion(std::vector<std::pair<std::string, Generator>>& out);
void registerLowerBody(std::vector<std::pair<std::string, Generator>>& out);
void registerUpperBody(std::vector<std::pair<std::string, Generator>>& out);
void registerDance(std::vector<std::pair<std::string, Generator>>& out);

}  // namespace mar::synth
