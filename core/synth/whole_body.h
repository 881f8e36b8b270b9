// The whole-body layer of the procedural model: what the parts an action does not name do while
// it runs. A person waving shifts their weight towards the waving side, turns the head and
// chest a little towards the hand, lets the other arm react, breathes and sways; a kicker's arms
// go out for balance. Applied by synthesize() to every generated clip (canonical frame), seeded,
// small, and never moving a planted foot (standing legs are re-solved with IK onto their ankles).
#pragma once
#include "core/synth/synth.h"

namespace mar::synth {

struct WholeBodyInput {
    PartSet driven = 0;        // parts the action drives (the catalog's)
    Posture posture = Posture::Standing;
    float phase = 0.0f;        // seeded phase (cycles) of breathing and sway
    float amp = 1.0f;          // seeded amplitude factor
    float lean = 0.0f;         // seeded -1..1: how much this performer leans into the gesture
};

// Adds the layer to m (canonical frame, 30 fps). Parts are "free" when the action does not drive
// them or when it drives them but leaves them still (an arm the generator never moves).
void addWholeBody(const Skeleton& sk, const Pose& start, const WholeBodyInput& in, Motion& m);

}  // namespace mar::synth
