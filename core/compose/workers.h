// A few persistent threads for the composer's parallel steps (lane generation, the finishing
// stages' halves): starting a thread per call costs about as much as some of the work it takes.
// Which thread runs an item never changes a result: each item writes only its own output.
#pragma once
#include <functional>

namespace mar::compose {

// Runs task(0) ... task(n - 1) and returns when all are done; task(0) runs on the calling thread
// first, the others on the shared workers. A call made while the workers serve another call (or
// in a forked child) runs its items on threads of its own. The first exception an item throws is
// rethrown here, after every item has finished. Returns the CPU time (ms) of the items that ran on
// other threads than the caller's (the caller's own shows in its thread clock).
double runParallel(int n, const std::function<void(int)>& task);

}  // namespace mar::compose
