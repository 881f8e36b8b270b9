// Which arm does it, from the words and the source: "use the left arm instead", "left hand
// instead", "just the left hand, not both", "not the left arm — raise the right one". On a
// one-arm clip naming the other side swaps sides; on a both-arms clip "only/just <side>" keeps
// that arm and holds the other still.
#pragma once
#include "core/edit/operators.h"

namespace mar::edit {

// The program with side operators rewritten for ctx.sourceParts; unchanged when the words name
// no single side with "instead", "only", "just", "rather" or "not <side>", or the source's arms
// are unknown.
EditProgram rewriteSides(const EditProgram& program, const EditContext& ctx);

}  // namespace mar::edit
