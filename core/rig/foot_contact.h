// Foot contacts and the ground: detection from joint motion, foot locking with two-bone IK
// during contacts, and keeping the soles on or above the floor (y = 0). Shared by the action
// library and the timeline composer (which must not add foot sliding at blend boundaries).
#pragma once
#include "core/motion/motion.h"

namespace mar::rig {

struct ContactOptions {
    float maxHeight = 0.035f;     // sole point height (m) below which a foot may be in contact
    float maxSpeed = 0.30f;       // sole horizontal speed (m/s) below which it may be in contact
    int minFrames = 3;            // shorter contacts are ignored
};

// Per-frame contact flags from sole heights and speeds.
std::vector<FootContact> detectContacts(const Motion& m, const ContactOptions& opt = {});

// For every contact interval, pins the foot where the interval starts (the ankle is moved back
// with two-bone IK, the sole kept on the floor), blending out over `blendFrames` after it ends.
// Uses m.contacts (detects them first when absent). Returns the mean correction applied (m).
// `only` (optional, one flag per frame) limits the corrections to flagged frames; contact
// intervals and pins are still found over the whole motion. Corrections under 0.5 mm are skipped.
// `keepLevel`: each contact stays at the height where it starts (a stair tread) instead of the floor.
float lockFeet(Motion& m, int blendFrames = 4, const std::vector<uint8_t>* only = nullptr, bool keepLevel = false);

// Lifts the root on frames where a sole point is below the floor, so nothing penetrates.
void clampToGround(Motion& m);
// The same with a floor height per frame (`floor[f]`, frames past its end use 0): an action
// that stands on its own ground (stair treads below the start) is not lifted back to y = 0.
void clampToGround(Motion& m, const std::vector<float>& floor);
// The ground a motion stands on by itself: empty when its soles stay above -10 cm (the floor,
// give or take a real capture's penetration), else per frame min(0, its lowest sole) — the
// treads of a stair descent — for clampToGround to keep.
std::vector<float> ownGround(const Motion& m);
// The floor a start pose stands on, by the same 10 cm rule: its lowest sole when that is more than
// 10 cm below y = 0 (the foot of a stair descent), else 0. Models generate from such a start on a
// floor raised to y = 0 (their clips, generators and clamps all work at y = 0) and lower the
// result back by this much.
float startFloor(const Skeleton& s, const Pose& start);

// Mean horizontal sole speed during contact, metres per frame (the foot-slide metric).
float meanFootSlide(const Motion& m);
// Deepest sole penetration below the floor over the motion (m, >= 0).
float maxPenetration(const Motion& m);

}  // namespace mar::rig
