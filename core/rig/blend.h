// Blending poses with per-joint weights: the one operation behind copying parts (SINC stitching,
// held parts), crossfades between part owners (timeline composer), blend-ins from a start pose
// (procedural model) and the fades of edit operators. A weight of 0 keeps `a` and 1 takes `b`
// bit for bit; in between, rotations follow the shortest-path slerp and the root translation a
// lerp (the same as lerpPose).
#pragma once
#include <array>

#include "core/motion/motion.h"

namespace mar::rig {

struct JointWeights {
    std::array<float, kNumJoints> rot{};   // per joint (rot[0] = pelvis orientation)
    float root = 0.0f;                     // root translation
    // `w` on the joints of `parts` (and on the root translation with Part::Root), 0 elsewhere.
    static JointWeights of(PartSet parts, float w = 1.0f);
};

Pose blendPoses(const Pose& a, const Pose& b, const JointWeights& w);
// dst = blendPoses(dst, b, w), touching only joints with a non-zero weight.
void blendInto(Pose& dst, const Pose& b, const JointWeights& w);

}  // namespace mar::rig
