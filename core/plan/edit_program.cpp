#include "core/plan/edit_program.h"

namespace mar {

const char* editOpName(EditOp op) {
    switch (op) {
        case EditOp::Speed: return "speed";
        case EditOp::Amplitude: return "amplitude";
        case EditOp::Height: return "height";
        case EditOp::Mirror: return "mirror";
        case EditOp::SideSwap: return "side_swap";
        case EditOp::Direction: return "direction";
        case EditOp::TurnScale: return "turn_scale";
        case EditOp::Repetitions: return "repetitions";
        case EditOp::Timing: return "timing";
        case EditOp::Posture: return "posture";
        case EditOp::AddAction: return "add_action";
        case EditOp::Suppress: return "suppress";
        case EditOp::Style: return "style";
        case EditOp::Stride: return "stride";
    }
    return "?";
}

}  // namespace mar

namespace mar {
namespace {

// One name table per detail enum, in enumerator order.
constexpr const char* kSpeed[] = {"faster", "slower"};
constexpr const char* kAmplitude[] = {"more", "less", "wider", "narrower", "bigger", "smaller"};
constexpr const char* kHeight[] = {"higher", "lower", "to_"};
constexpr const char* kSideSwap[] = {"swap", "to_left", "to_right"};
constexpr const char* kDirection[] = {"reverse", "turn_other_way", "forward", "backward", "left", "right", "clockwise", "counterclockwise"};
constexpr const char* kTurnScale[] = {"more", "less", "set"};
constexpr const char* kRepetition[] = {"add", "remove", "set"};
constexpr const char* kTiming[] = {"start_earlier", "start_later", "hold", "pause", "stop_at_end", "truncate", "end_later"};
constexpr const char* kPosture[] = {"lean_forward", "lean_back", "lean_left", "lean_right", "bend", "straighten",
                                    "back_straight", "arms_shoulder_height", "knees_bent", "look_down", "look_up",
                                    "look_forward", "look_left", "look_right", "look_back", "place:"};
constexpr const char* kAddAction[] = {"add", "replace"};
constexpr const char* kSuppress[] = {"action", "parts"};
constexpr const char* kStyle[] = {"smoother", "sharper", "relaxed", "energetic", "tired", "angry", "happy",
                                  "sad", "stiff", "natural", "careful", "confident", "sneaky", "old",
                                  "drunk", "proud", "nervous", "robot", "zombie", "feminine", "masculine"};
constexpr const char* kStride[] = {"further", "shorter", "longer_steps", "smaller_steps"};

template <class K, size_t N>
const char* nameOf(const char* const (&names)[N], K k) {
    auto i = static_cast<size_t>(k);
    return i < N ? names[i] : "?";
}

// The enumerator whose name is `name`; a name ending in a separator ("to_", "place:") is a
// prefix whose rest goes to `target`.
template <class K, size_t N>
bool parseInto(const char* const (&names)[N], std::string_view name, EditOperator& o) {
    for (size_t i = 0; i < N; ++i) {
        std::string_view n = names[i];
        bool prefix = n.back() == '_' || n.back() == ':';
        if (prefix ? (name.size() >= n.size() && name.substr(0, n.size()) == n) : name == n) {
            o.detail = static_cast<K>(i);
            o.target = prefix ? std::string(name.substr(n.size())) : std::string();
            return true;
        }
    }
    return false;
}

}  // namespace

std::string detailName(const EditOperator& o) {
    struct V {
        const EditOperator& o;
        std::string operator()(std::monostate) const { return ""; }
        std::string operator()(SpeedDir k) const { return nameOf(kSpeed, k); }
        std::string operator()(AmplitudeKind k) const { return nameOf(kAmplitude, k); }
        std::string operator()(HeightDir k) const { return nameOf(kHeight, k) + (k == HeightDir::ToLevel ? o.target : ""); }
        std::string operator()(SideSwapKind k) const { return nameOf(kSideSwap, k); }
        std::string operator()(DirectionKind k) const { return nameOf(kDirection, k); }
        std::string operator()(TurnScaleKind k) const { return nameOf(kTurnScale, k); }
        std::string operator()(RepetitionKind k) const { return nameOf(kRepetition, k); }
        std::string operator()(TimingKind k) const { return nameOf(kTiming, k); }
        std::string operator()(PostureKind k) const { return nameOf(kPosture, k) + (k == PostureKind::Place ? o.target : ""); }
        std::string operator()(AddActionKind k) const { return nameOf(kAddAction, k); }
        std::string operator()(SuppressKind k) const { return nameOf(kSuppress, k); }
        std::string operator()(StyleKind k) const { return nameOf(kStyle, k); }
        std::string operator()(StrideKind k) const { return nameOf(kStride, k); }
    };
    return std::visit(V{o}, o.detail);
}

bool setDetail(EditOperator& o, std::string_view name) {
    if (name.empty()) {
        o.detail = std::monostate{};
        o.target.clear();
        return true;
    }
    switch (o.op) {
        case EditOp::Speed: return parseInto<SpeedDir>(kSpeed, name, o);
        case EditOp::Amplitude: return parseInto<AmplitudeKind>(kAmplitude, name, o);
        case EditOp::Height: return parseInto<HeightDir>(kHeight, name, o);
        case EditOp::Mirror: return false;
        case EditOp::SideSwap: return parseInto<SideSwapKind>(kSideSwap, name, o);
        case EditOp::Direction: return parseInto<DirectionKind>(kDirection, name, o);
        case EditOp::TurnScale: return parseInto<TurnScaleKind>(kTurnScale, name, o);
        case EditOp::Repetitions: return parseInto<RepetitionKind>(kRepetition, name, o);
        case EditOp::Timing: return parseInto<TimingKind>(kTiming, name, o);
        case EditOp::Posture: return parseInto<PostureKind>(kPosture, name, o);
        case EditOp::AddAction: return parseInto<AddActionKind>(kAddAction, name, o);
        case EditOp::Suppress: return parseInto<SuppressKind>(kSuppress, name, o);
        case EditOp::Style: return parseInto<StyleKind>(kStyle, name, o);
        case EditOp::Stride: return parseInto<StrideKind>(kStride, name, o);
    }
    return false;
}

}  // namespace mar
