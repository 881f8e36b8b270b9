// Joint angular speed and acceleration: the largest one-frame change of a local joint rotation
// (what reads as a "pop") and a post-pass that bounds speed and acceleration by spreading the
// offending changes over their neighbours. Every procedural output goes through the post-pass;
// `marionette metrics` reports the largest change. Bounds are given per frame at 30 fps (real
// walking changes a joint by at most ~20 degrees per frame) and scale with the motion's fps.
#pragma once
#include <algorithm>

#include "core/motion/motion.h"

namespace mar::rig {

constexpr float kMaxJointStepDeg = 20.0f;  // flag bound: degrees per frame at 30 fps

// The flag bound for an action with its own speed bound (`rateDeg`, 0 = the general 16): the
// rate plus the same 4 degree margin the general pair keeps, never below kMaxJointStepDeg.
inline float jointStepFlagDeg(float rateDeg) { return rateDeg > 0.0f ? std::max(kMaxJointStepDeg, rateDeg + 4.0f) : kMaxJointStepDeg; }

// The largest geodesic change of a local joint rotation (pelvis orientation included) between
// consecutive frames, in degrees per frame scaled to 30 fps. `frame` is the later frame.
struct JointStep {
    float deg = 0.0f;
    int joint = -1;
    int frame = -1;
};
JointStep largestJointStep(const Motion& m);

struct RateLimits {
    float stepDeg = 16.0f;    // speed bound, degrees per frame at 30 fps (below the flag bound)
    float accelDeg = 10.0f;   // acceleration bound, degrees per frame^2 at 30 fps
    int maxPasses = 1500;     // smoothing passes per joint (each spreads a change by ~one frame)
};

// Smooths, per joint, the frames where a one-frame change or the change of the angular velocity
// exceeds the bounds (the first and last frame stay fixed; motions within bounds are untouched).
// Rotations only: callers re-pin planted feet afterwards (lockFeet), or pass `planted` (one flag
// pair per frame): a leg's joints are then never changed on frames where its foot is planted.
// Returns the frames changed.
int limitJointRates(Motion& m, const RateLimits& lim = {}, const std::vector<FootContact>* planted = nullptr);

}  // namespace mar::rig
