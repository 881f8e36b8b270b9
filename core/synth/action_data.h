// Tuning tables of the procedural action library, read from JSON assets (assets/actions/):
// gait styles (gaits.json), key poses in anatomical angles (key_poses.json) and seconds per
// repetition (repetitions.json). Each table is parsed and validated once; the built-in ones are
// embedded at build time, so a broken one is a build bug (the accessor aborts with the reason).
// fromJson() returns the reason instead, for tests and tools. Numbers are read as double and
// cast to float, which gives the same float as the C++ literal for the values written there.
#pragma once
#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/synth/gait.h"
#include "core/synth/pose_body.h"
#include "core/util/result.h"

namespace mar::synth {

// ---- gaits.json ----
using GaitField = float GaitStyle::*;

// Changes to a style: fields multiplied, then added to, then set.
struct GaitModifier {
    std::vector<std::pair<GaitField, float>> scale, add, set;
    void apply(GaitStyle& s) const;
};

// A style that scales with the prompt's speed multiplier k (see gaits.json's comment).
struct GaitPreset {
    float kMin = 1.0f, kMax = 1.0f;
    GaitStyle style;
    float speedJitter = -1.0f, armSwingJitter = -1.0f, stepWidthJitter = -1.0f;  // < 0: none (no draw)
    float cadenceSpeedExp = 0.0f, armSwingSpeedExp = 0.0f, clearancePerSpeed = 0.0f;
    bool hasBrisk = false;
    float briskAbove = 0.0f;
    GaitModifier brisk;
    // The style at speed multiplier `speedMul`; draws from `var` for the jittered fields.
    GaitStyle at(Variation& var, float speedMul) const;
};

struct GaitStyleMod {
    std::vector<std::string> names;  // prompt styles ("tired", ...)
    GaitModifier mod;
};

struct GaitAction {
    std::string preset;
    float speedFactor = 1.0f;          // times the prompt's speed
    GaitModifier mod;                  // the action's own look
    GaitModifier backward, sideways;   // by direction of travel
    std::vector<GaitStyleMod> styles;
    float treadM = 0.0f;               // > 0: speed = one tread per step (stairs)
    float cadencePerSpeed = 0.0f;      // > 0: cadence = this * prompt speed (turning on the spot)
    float degPerStep = 0.0f;           // turning on the spot: degrees per pivot step
};

class GaitTable {
public:
    static Result<GaitTable> fromJson(const std::string& text);
    const GaitAction* action(const std::string& id) const;
    const GaitPreset* preset(const std::string& name) const;
    std::vector<std::string> actionIds() const;

private:
    std::map<std::string, GaitPreset> presets_;
    std::map<std::string, GaitAction> actions_;
};

const GaitTable& gaitTable();  // the embedded assets/actions/gaits.json

// The generator of gait action `id` (walk, run, turn, ...) driven by `t`, which must outlive
// it; empty when `t` has no such gait. The registry binds gaitTable(); tests bind edited tables.
Generator makeGaitGenerator(const std::string& id, const GaitTable& t);

// ---- key_poses.json ----
// Named BodyAngles. A pose may name a `base` pose and legs/arms relative to a side the caller
// gives ("leg_side"/"leg_other", e.g. the kneeling leg of a half kneel); "arms" is written for
// the left arm and mirrored onto the right (dir.x and twist negated).
class KeyPoseTable {
public:
    static Result<KeyPoseTable> fromJson(const std::string& text);
    bool has(const std::string& name) const { return poses_.count(name) != 0; }
    // The pose with the sided parts resolved for `side` (Left or Right). The name must exist
    // (programmer error otherwise: the built-in table is checked for every name the code uses).
    const keys::BodyAngles& get(const std::string& name, Side side = Side::Left) const;

private:
    std::map<std::string, std::array<keys::BodyAngles, 2>> poses_;  // [0] side Left, [1] Right
};

const KeyPoseTable& keyPoseTable();  // the embedded assets/actions/key_poses.json
// Names the generators ask for; the embedded table must hold each.
const std::vector<std::string>& requiredKeyPoses();

// ---- repetitions.json ----
class RepetitionTable {
public:
    static Result<RepetitionTable> fromJson(const std::string& text);
    float perRepetitionS(const std::string& action) const;  // 0 when not listed

private:
    std::map<std::string, float> per_;
};

const RepetitionTable& repetitionTable();  // the embedded assets/actions/repetitions.json

}  // namespace mar::synth
