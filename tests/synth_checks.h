// Plausibility checks shared by the action-library tests: foot slide, joint limits, ground
// penetration, jerk, determinism and seed variation.
#pragma once
#include <string>
#include <vector>

#include "core/synth/synth.h"

namespace mar::test {

struct Plausibility {
    float footSlide = 0;          // mean sole slide during contact, m/frame
    float penetration = 0;        // deepest sole point below the floor, m
    std::string limit;            // first joint-limit violation, "" when none
    float maxJerk = 0;            // max joint-position jerk, m/s^3 (third differences at 30 fps)
};

Plausibility checkPlausibility(const Motion& m);
// Synthesises one action (canonical start unless `start` is given).
Motion synthOrDie(const ActionSpec& spec, uint32_t seed = 1, const std::optional<Pose>& start = std::nullopt,
                  std::optional<float> duration = std::nullopt);
ActionSpec spec(const std::string& action);
// Largest joint-position difference between two motions of equal length (m).
float maxJointDifference(const Motion& a, const Motion& b);

// The wave checks of the action library, for either hand (doctest CHECKs): the wrist is above
// the shoulder most of the clip, the other wrist reacts a little (2-16 cm), and the wave rate, from the spacing
// of the lateral wrist maxima while the hand is up (median period), is 1.5-3 Hz.
void checkWave(const Motion& m, Side side);

// Lowest of the ankles and feet above their rest height (how far the soles are off the floor).
float soleHeight(const Motion& m, const JointPositions& p);
// Lowest vertex of the mannequin's skinned mesh, every `step`-th frame: where the viewer's feet are.
std::vector<float> meshLows(const Motion& m, int step = 1);
// Horizontal facing direction from the hip and shoulder lines (unit, y = 0).
vec3 facing(const JointPositions& p);

constexpr float kMaxFootSlide = 0.01f;    // m per frame (issue: < 1 cm/frame)
constexpr float kMaxPenetration = 0.01f;  // m
constexpr float kMaxJerk = 15000.0f;      // m/s^3 at 30 fps; a 1 m/s velocity kink scores ~900, a 1 cm one-frame pop ~270

}  // namespace mar::test
