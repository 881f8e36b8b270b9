// Reference figures from real motion captures (`marionette bench --mocap DIR`): every BVH in a
// folder is imported (retargeted onto SMPL when needed) and measured the way the procedural
// actions are judged, so the two can be compared number by number.
#pragma once
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "core/motion/motion.h"

namespace mar::app {

// Figures of one motion (30 fps SMPL motion, Y up, metres). NaN where a figure does not apply.
struct MotionFigures {
    int frames = 0;
    float fps = 0.0f;
    float duration = 0.0f;        // s
    float height = 0.0f;          // standing height at frame 0: head joint + crown - lowest sole, m
    float netSpeed = 0.0f;        // horizontal root displacement / duration, m/s
    float pathSpeed = 0.0f;       // horizontal root path length (smoothed) / duration, m/s
    float cadence = NAN;          // steps/min between the first and last swing peak of either ankle
                                  // (peaks >= 4 cm above the stance level); NaN with fewer than 2 steps
    int steps = 0;
    float bobCm = NAN;            // pelvis vertical range (5th-95th percentile, 1 s trend removed), cm; with steps only
    float waveHz = NAN;           // wrist lateral oscillation while above the shoulder (longest run >= 1 s)
    int waveSide = 0;             // 1 = left wrist, -1 = right wrist, 0 = none raised
    float waveCycles = 0.0f;
    std::array<float, 2> wristPeak{};   // max (wrist y - same-side shoulder y), m: [left, right]
    std::array<float, 2> ankleFloor{};  // max (ankle y - pelvis y), m: [left, right] (kicks get near 0 or above)
    std::array<float, 7> partActivity{};  // mean joint angular speed per body part (DESIGN §4.2 order), deg/s
};

MotionFigures measureMotion(const Motion& m);

// Imports and measures every *.bvh in `dir`, printing one block per clip and a summary table.
// Returns 0 when at least one clip was measured, 1 (with a one-line reason) otherwise.
int runMocapReference(const std::string& dir);

// `bench --naturalness [DIR...]` (bench/naturalness.cpp): real clips against both models, per
// action, figure by figure. No DIR: ../shared/data (or $MARIONETTE_SHARED_DATA) bvh/ and the
// held-back CMU trials; skipped with a message (exit 0) when absent. `perSeed`: each seed's value
// next to the mean (out of range marked), so a failing seed is named; `actions`: only these
// (empty = all).
int runNaturalness(const std::vector<std::string>& dirs, bool perSeed = false, const std::vector<std::string>& actions = {});

}  // namespace mar::app
