// Repetitions in a clip: flight phases (jumps), gait cycles (locomotion) and oscillations
// (waves, claps, squats...), for the Repetitions operator and Occurrence windows.
#pragma once
#include <string>
#include <vector>

#include "core/motion/motion.h"

namespace mar::edit {

struct FrameSpan {
    int begin = 0, end = 0;  // frames [begin, end)
    int length() const { return end - begin; }
};

// Runs of at least `minFrames` frames with both soles higher than `minClearance` (m).
std::vector<FrameSpan> flightPhases(const Motion& m, float minClearance = 0.05f, int minFrames = 2);

struct Cycles {
    std::string signal = "none";   // "flight", "gait", "oscillation", "action" (one returning movement) or "none"
    int count = 0;                 // repetitions the clip shows (jumps, gait cycles, oscillations)
    // Cycle boundaries (frames, increasing): cycle i spans [bounds[i], bounds[i+1]]; the poses at
    // consecutive bounds are at the same phase, so a cycle can be copied or cut out.
    std::vector<int> bounds;
    float period = 0.0f;           // median cycle length, frames
    // Frames each repetition covers, one per counted repetition (for "the second time").
    std::vector<FrameSpan> occurrences;
};

// `parts` narrows the oscillation features (0 = every end effector and the pelvis height).
Cycles detectCycles(const Motion& m, PartSet parts = 0);

}  // namespace mar::edit
