// EditProgram: what the edit grammar (core/text/edit_parser.h) produces from an edit text and
// the motion-editing operators (core/edit/operators.h) apply to a clip (DESIGN §4.6, TMED).
// Each operator says which body parts it touches, when (a time window), how much (a
// magnitude), and which words produced it.
#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "core/plan/action_plan.h"

namespace mar {

enum class EditOp {
    Speed,        // SpeedDir; magnitude.factor = speed ratio (2 = twice as fast)
    Amplitude,    // AmplitudeKind; factor on the movement
    Height,       // HeightDir; end effectors of `parts` raised/lowered (meters or factor)
    Mirror,       // no detail; whole-body left/right mirror ("mirror it", "do it the other way round")
    SideSwap,     // SideSwapKind; swap sides of `parts` only ("with the other hand", "opposite leg")
    Direction,    // DirectionKind
    TurnScale,    // TurnScaleKind; factor (>1 "turn further", <1 "turn less") or degrees
    Repetitions,  // RepetitionKind; magnitude.count (one more time / only twice / three times)
    Timing,       // TimingKind
    Posture,      // PostureKind; degrees or factor
    AddAction,    // AddActionKind; `action` composed onto the clip with the SINC rules ("while waving")
    Suppress,     // SuppressKind; remove the movement of `parts` or an action ("don't jump")
    Style,        // StyleKind; expanded into the primitive operators (core/edit/operators.cpp)
    Stride,       // StrideKind; factor or meters
};
const char* editOpName(EditOp op);

// The sub-kind of each operator (EditOperator::detail). The names detailName() gives (used in the
// JSON output, explanations and assets/text/edit_vocabulary.json) are in the comments.
enum class SpeedDir { Faster, Slower };                                             // faster slower
enum class AmplitudeKind { More, Less, Wider, Narrower, Bigger, Smaller };         // more less wider ...
enum class HeightDir { Higher, Lower, ToLevel };  // higher lower to_<level>: EditOperator::target is the level
                                                  // (shoulder, chest, head, waist, overhead, ...)
enum class SideSwapKind { Swap, ToLeft, ToRight };                                   // swap to_left to_right
// reverse (locomotion backwards/forwards), turn_other_way, or a target direction (with degrees
// when given: "45 degree crawl direction left"); the operator layer handles forward backward left right.
enum class DirectionKind { Reverse, TurnOtherWay, Forward, Backward, Left, Right, Clockwise, Counterclockwise };
enum class TurnScaleKind { More, Less, Set };                                        // more less set (degrees = the angle asked for)
enum class RepetitionKind { Add, Remove, Set };                                      // add remove set
// start_earlier start_later hold pause stop_at_end truncate end_later ("stop jumping later": it lasts longer)
enum class TimingKind { StartEarlier, StartLater, Hold, Pause, StopAtEnd, Truncate, EndLater };
// lean_forward lean_back lean_left lean_right bend straighten back_straight arms_shoulder_height
// knees_bent look_down look_up look_forward look_left look_right look_back place:<landmark>
// (Place: the parts go to / stay at EditOperator::target, a body landmark or place: "keep the left
// hand on the right shoulder" -> right_shoulder, "hands closer to the face" -> face with factor =
// how much closer, "keep arms in front" -> front).
enum class PostureKind {
    LeanForward, LeanBack, LeanLeft, LeanRight, Bend, Straighten, BackStraight, ArmsShoulderHeight,
    KneesBent, LookDown, LookUp, LookForward, LookLeft, LookRight, LookBack, Place
};
enum class AddActionKind { Add, Replace };                                           // add replace ("instead")
enum class SuppressKind { Action, Parts };                                           // action (`action` set) parts
// The style names of both vocabularies (assets/text/*.json); lower-case in detailName().
enum class StyleKind {
    Smoother, Sharper, Relaxed, Energetic, Tired, Angry, Happy, Sad, Stiff, Natural, Careful,
    Confident, Sneaky, Old, Drunk, Proud, Nervous, Robot, Zombie, Feminine, Masculine
};
enum class StrideKind { Further, Shorter, LongerSteps, SmallerSteps };               // further shorter longer_steps smaller_steps

// monostate: no detail (Mirror; an operator built without one uses its default direction).
// The alternative always belongs to EditOperator::op (setDetail() enforces it).
using EditDetail = std::variant<std::monostate, SpeedDir, AmplitudeKind, HeightDir, SideSwapKind, DirectionKind, TurnScaleKind,
                                RepetitionKind, TimingKind, PostureKind, AddActionKind, SuppressKind, StyleKind, StrideKind>;


// When an operator applies. Whole/Start/End/Middle cover [from, to] of the clip; Occurrence the
// `occurrence`-th repetition. During: the time of an action or phase named in `during`:
//   - an action id of the catalog (core/plan/catalog.h: "turn", "jump", "stand_up", "wave", ...):
//     while that action plays ("when turning", "stand up faster" scopes the verb's action);
//   - "before <action id>" / "after <action id>": the time before it starts / after it ends
//     ("before standing up" -> "before stand_up").
//   The edit parser produces only these forms. The operator layer treats a During it cannot locate
//   in the clip as the whole clip, and one naming the clip's own action as Whole.
struct TimeWindow {
    enum class Kind { Whole, Start, End, Middle, Occurrence, During };
    Kind kind = Kind::Whole;
    float from = 0.0f, to = 1.0f;     // normalised clip time [0,1] covered (Start = [0, .33], End = [.67, 1], ...)
    int occurrence = 0;               // 1-based repetition ("the second time"), for Occurrence
    std::string during;               // for During: "<action id>", "before <action id>" or "after <action id>"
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
    EditDetail detail;                // sub-kind, see EditOp
    std::string target;               // HeightDir::ToLevel: the level; PostureKind::Place: the landmark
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

// The detail's name: "faster", "to_shoulder", "place:face", "" for none.
std::string detailName(const EditOperator& o);
// Sets o.detail (and o.target) from a name detailName() gives for o.op; "" clears it. False (o
// unchanged) when o.op has no detail of that name.
bool setDetail(EditOperator& o, std::string_view name);
// The detail as K when it holds one ("is it Slower?": detailIs(o, SpeedDir::Slower)).
template <class K>
std::optional<K> detailAs(const EditOperator& o) {
    if (const K* k = std::get_if<K>(&o.detail)) return *k;
    return std::nullopt;
}
template <class K>
bool detailIs(const EditOperator& o, K k) {
    const K* have = std::get_if<K>(&o.detail);
    return have && *have == k;
}

}  // namespace mar
