// TEACH composition in time (DESIGN §4.3): alignment of the next action to the end of the
// previous one, and the Slerp transition that replaces its first frames. The timeline composer
// and the prompt planner both use these.
#pragma once
#include "core/motion/motion.h"

namespace mar::compose {

constexpr int kTeachTransitionFrames = 8;

// Rotates `next` about the vertical axis by the heading difference between prev's last pose and
// next's first pose, and translates it so its root starts at prev's last horizontal position
// (heights kept).
Motion alignTo(const Pose& prevLast, const Motion& next);

// Replaces the first `frames` frames of `next` by a Slerp from `prevLast` to next[frames]
// (weights evenly spaced in (0,1), end points excluded) on all joint rotations including the
// pelvis; translation linear. Length unchanged. frames <= 0 leaves it as is.
void slerpTransition(const Pose& prevLast, Motion& next, int frames = kTeachTransitionFrames);

// Mean joint-position distance between two poses (metres): the transition-distance metric.
float transitionDistance(const Skeleton& s, const Pose& a, const Pose& b);

// Appends `next` to `seq`: aligned, transitioned, concatenated. Contacts are kept when both
// have them. Returns the transition distance before and after the Slerp.
struct AppendReport {
    float distanceBefore = 0, distanceAfter = 0;
    int boundaryFrame = 0;  // index in seq of next's first frame
};
AppendReport appendTeach(Motion& seq, const Motion& next, int transitionFrames = kTeachTransitionFrames, bool align = true);

}  // namespace mar::compose
