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
