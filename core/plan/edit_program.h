// EditProgram: what the edit grammar (core/text/edit_parser.h) produces from an edit text and
// the motion-editing operators (core/edit/operators.h) apply to a clip (DESIGN §4.6, TMED).
// Each operator says which body parts it touches, when (a time window), how much (a
// magnitude), and which words produced it.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "core/plan/action_plan.h"

namespace mar {

enum class EditOp {
    Speed,        // detail "faster" | "slower"; magnitude.factor = speed ratio (2 = twice as fast)
    Amplitude,    // detail "more" | "less" | "wider" | "narrower" | "bigger" | "smaller"; factor on the movement
    Height,       // detail "higher" | "lower"; end effectors of `parts` raised/lowered (meters or factor)
    Mirror,       // whole-body left/right mirror ("mirror it", "do it the other way round" for sided actions)
    SideSwap,     // swap sides of `parts` only ("with the other hand", "opposite leg", "left instead of right")
    Direction,    // detail "reverse" (locomotion backwards/forwards), "turn_other_way"
    TurnScale,    // scale the turn angle; factor (>1 "turn further", <1 "turn less") or degrees
    Repetitions,  // detail "add" | "remove" | "set"; magnitude.count (one more time / only twice / three times)
    Timing,       // detail "start_earlier" | "start_later" | "hold" | "pause" | "stop_at_end" | "truncate"
    Posture,      // detail "lean_forward" | "lean_back" | "bend" | "straighten" | "back_straight" |
                  // "arms_shoulder_height" | "look_down" | "look_up" | "knees_bent"; degrees or factor
    AddAction,    // `action` composed onto the clip with the SINC rules ("while waving")
    Suppress,     // remove the movement of `parts` ("without moving the arms") or an action ("don't jump")
    Style,        // detail "energetic" | "tired" | "smoother" | "sharper" | "relaxed" | "angry" | ...
    Stride,       // detail "further" | "shorter" | "longer_steps" | "smaller_steps"; factor or meters
};
const char* editOpName(EditOp op);

struct TimeWindow {
    enum class Kind { Whole, Start, End, Middle, Occurrence, During };
    Kind kind = Kind::Whole;
    float from = 0.0f, to = 1.0f;     // normalised clip time [0,1] covered (Start = [0, .33], End = [.67, 1], ...)
    int occurrence = 0;               // 1-based repetition ("the second time"), for Occurrence
    std::string during;               // action or phase name ("turning", "jump"), for During
    std::string words;
};

struct Magnitude {
    float factor = 1.0f;              // relative strength: "a bit" 1.2, default 1.4, "much" 1.8, "twice" 2
    std::optional<float> meters;      // "10 cm" -> 0.1
    std::optional<float> degrees;     // "45 degrees"
    std::optional<int> count;         // repetitions
    std::string words;
};

struct EditOperator {
    EditOp op = EditOp::Amplitude;
    PartSet parts = 0;                // 0 = the whole body / whatever the clip's action drives
    TimeWindow window;
    Magnitude magnitude;
    std::string detail;               // sub-kind, see EditOp
    std::optional<ActionSpec> action; // AddAction / Suppress of an action
    std::vector<std::string> words;   // the input words that produced it
};

struct EditProgram {
    std::string input;
    std::vector<EditOperator> ops;
    std::vector<std::string> unused;  // words that did not contribute
    bool understood = false;          // false: no operator recognised (the edit changes nothing)
    std::vector<std::string> notes;
};

}  // namespace mar
