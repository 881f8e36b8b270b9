// `marionette edit`: apply an edit text to a motion file (DESIGN §4.6, §8).
#pragma once
#include "app/commands.h"

namespace mar::app {

// marionette edit INPUT.(json|bvh) --text "EDIT" [--strength S] [--source "PROMPT"] [--seed N]
//                 [--json] -o OUTPUT.(json|bvh)
// Prints one line per applied operator and per skipped one (with its reason); --json prints the
// parsed edit program instead. Exit 1 with a one-line reason on bad arguments or files.
int cmdEdit(const ArgList& args);

}  // namespace mar::app
