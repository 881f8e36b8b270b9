// Depth and extent on actions that go down (squat, lunge, crouch, sit, kneel) or bend (bow):
// "go deeper", "lower", "not so low", "bow less", "not as bent" are about how far the action
// goes, not a posture laid over it. With the source action known, those operators become one
// amplitude change of the action's own movement (the pelvis depth scales with it), in the
// direction the words say.
#pragma once
#include "core/edit/operators.h"

namespace mar::edit {

// The program with depth operators rewritten for ctx.sourceAction; unchanged when the source is
// not a depth action or nothing in the program is about depth.
EditProgram rewriteDepth(const EditProgram& program, const EditContext& ctx);

}  // namespace mar::edit
