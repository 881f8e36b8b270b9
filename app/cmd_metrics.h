// `marionette metrics`: motion quality figures for a motion file (core/metrics/metrics.h).
#pragma once
#include "app/commands.h"

namespace mar::app {

// marionette metrics MOTION.(json|bvh) [--json] [--boundaries f1,f2,...] [--window N]
//                    [--unblended MOTION]
// Prints an aligned table, or one JSON object with --json. Exit 0, or 1 with a one-line reason.
int cmdMetrics(const ArgList& args);

}  // namespace mar::app
