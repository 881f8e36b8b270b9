// Building blocks the action generators share: timing curves, seeded variation, body frames,
// limb IK on a canonical pose, foot geometry. Canonical frame: the action starts with the
// pelvis above the origin, facing +Z; synthesize() moves the result to where the body is.
#pragma once
#include <cstdint>
#include <initializer_list>
#include <random>

#include "core/motion/kinematics.h"

namespace mar::rig {

// ---- timing curves (t in [0,1] unless noted) ----
float clamp01(float t);
float minJerk(float t);                       // 10t^3 - 15t^4 + 6t^5
float smooth(float t);                        // 3t^2 - 2t^3
// 0 -> 1 over [a0,a1], holds 1, then 1 -> 0 over [r0,r1] (minimum-jerk edges).
float envelope(float t, float a0, float a1, float r0, float r1);
// Smooth "on" between a and b with ramp length r at each end (t in seconds or any unit).
float window(float t, float a, float b, float r);

// Piecewise minimum-jerk interpolation through (time, value) keys sorted by time: zero velocity
// and acceleration at every key, so curves built from keys never pop. Clamped outside.
float keyframes(float t, std::initializer_list<std::pair<float, float>> keys);
// Smooth early-peaking bump on [0,1] (0 at both ends, finite slopes): peak near `peakAt`.
float liftBump(float phi, float peakAt = 0.5f);

// ---- seeded variation: what makes two seeds visibly different but both valid ----
struct Variation {
    std::mt19937 rng;
    explicit Variation(uint32_t seed) : rng(seed ? seed : 1u) {}
    float uniform(float lo, float hi);
    float jitter(float centre, float relSpread);   // centre * (1 + U(-spread, spread))
    float amp = 1.0f;        // overall amplitude factor (~0.85..1.15)
    float tempo = 1.0f;      // overall speed factor (~0.9..1.1)
    float asym = 0.0f;       // left/right asymmetry (-1..1)
    float phase = 0.0f;      // phase offset in cycles
    void roll();             // draws amp/tempo/asym/phase
};

// ---- body geometry helpers ----
enum class Posture { Standing, Sitting, Crouching, Kneeling, Lying };
const char* postureName(Posture p);
// Classifies a pose by pelvis height and knee/hip flexion (skeleton-relative).
Posture classifyPosture(const Skeleton& s, const Pose& p);

// Sole points of a foot in world space: heel and toe (ball) on the underside.
struct SolePoints {
    vec3 heel, toe;
};
SolePoints solePoints(const Skeleton& s, const Pose& p, Side side);
SolePoints solePoints(const Skeleton& s, const JointPositions& j, const std::array<quat, kNumJoints>& g, Side side);
// Lowest sole point height of both feet (negative = below the floor).
float lowestSole(const Skeleton& s, const Pose& p);

// Ankle rotation (local) that makes the foot's global orientation = yaw(heading) * pitch about X
// (positive pitch = toes up); keeps the foot flat on the floor when pitch is 0.
void setFootOrientation(Pose& p, Side side, float heading, float pitchDeg, float rollDeg = 0.0f);
// Places the ankle at `ankle` (world) with the knee bending towards `kneeDir` (world).
float legIK(const Skeleton& s, Pose& p, Side side, const vec3& ankle, const vec3& kneeDir);
// Places the wrist at `wrist` (world) with the elbow pointing towards `elbowDir` (world).
float armIK(const Skeleton& s, Pose& p, Side side, const vec3& wrist, const vec3& elbowDir);
// Orients the wrist joint (local) so that the hand points along `dir` (world) as best it can.
void setHandDirection(const Skeleton& s, Pose& p, Side side, const vec3& dir);

// World transform / rotation of joint j alone: the same products in the same order as
// forwardKinematics / globalRotations (so bit-identical entries), along j's chain only.
mat4 jointWorldMatrix(const Skeleton& s, const Pose& p, int j);
quat jointWorldRotation(const Pose& p, int j);
// Global transform of the chest (spine3), for expressing hand targets relative to the torso.
mat4 chestFrame(const Skeleton& s, const Pose& p);
vec3 inChest(const Skeleton& s, const Pose& p, const vec3& local);  // chest-local point -> world
// Neutral standing pose: arms hanging relaxed at the sides, slight knee and elbow flexion.
Pose neutralStance(const Skeleton& s);
// Neutral relaxed arm rotations written into p (collar, shoulder, elbow, wrist) for one side.
void relaxArm(Pose& p, Side side, float swingDeg = 0.0f, float elbowDeg = 12.0f);

int sideJoint(Side s, int leftJoint);  // LeftX -> RightX for Side::Right
inline float sideSign(Side s) { return s == Side::Right ? -1.0f : 1.0f; }  // +X is the left

// Writes the joints of `parts` from `src` into `dst` (rotations; root translation with Root):
// blendInto (rig/blend.h) with weight 1 on those parts.
void copyParts(Pose& dst, const Pose& src, PartSet parts);

}  // namespace mar::rig
