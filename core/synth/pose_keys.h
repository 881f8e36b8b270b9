// Key poses with floor anchors: the engine behind the whole-body and lower-body actions
// (sitting, kneeling, floor work, kicks). A generator authors a few key poses in anatomical
// angles (joint rotations only) and says which body surface points rest on the floor in each;
// the evaluator interpolates the rotations with minimum-jerk timing and places the root so that
// points that stay on the floor do not move (the body pivots about its supports, the way a
// person does), then pins planted feet and hands exactly with two-bone IK. Canonical frame
// (Y up, metres, facing +Z, left = +X), 30 fps.
#pragma once
#include <array>
#include <functional>
#include <optional>
#include <vector>

#include "core/rig/rig.h"

// The procedural model is built on the kinematics toolbox.
namespace mar::synth { using namespace mar::rig; }

namespace mar::synth::keys {

// Surface points that can carry the body. Each lies on the skin (not at the joint), so a point
// "on the floor" means y = 0 there and the joint sits at its radius above it.
enum class Contact : int {
    LSole, RSole,      // ball of the foot (toe sole point); flat feet have the heel at y = 0 too
    LKnee, RKnee,      // front of the knee / top of the shin
    LPalm, RPalm,      // centre of the palm
    Seat,              // under the ischia (sitting upright on the floor or a seat)
    Sacrum,            // back of the pelvis (lying on the back)
    Back,              // upper back (lying on the back)
    Count
};
using ContactSet = unsigned;
constexpr ContactSet cbit(Contact c) { return 1u << static_cast<int>(c); }
constexpr ContactSet kFeet = cbit(Contact::LSole) | cbit(Contact::RSole);
constexpr ContactSet kKnees = cbit(Contact::LKnee) | cbit(Contact::RKnee);
constexpr ContactSet kPalms = cbit(Contact::LPalm) | cbit(Contact::RPalm);
inline ContactSet sole(Side s) { return cbit(s == Side::Left ? Contact::LSole : Contact::RSole); }
inline ContactSet knee(Side s) { return cbit(s == Side::Left ? Contact::LKnee : Contact::RKnee); }
inline ContactSet palm(Side s) { return cbit(s == Side::Left ? Contact::LPalm : Contact::RPalm); }

// World position of a contact point for a posed body.
vec3 contactPoint(const Skeleton& s, const JointPositions& j, const std::array<quat, kNumJoints>& g, Contact c);
// Contacts within `tol` metres of the floor (used to anchor a start pose).
ContactSet contactsNear(const Skeleton& s, const Pose& p, float tol = 0.03f);
// Lowest skin point of the body (joints with approximate radii; soles, knees, hands, back).
float lowestBodyPoint(const Skeleton& s, const Pose& p);

// Swings each free limb (arm or leg none of whose contacts are in `held`) about its shoulder or
// hip so that no skin point of it lies below floorY; supports and the root are left alone.
void liftFreeLimbs(const Skeleton& s, Pose& p, ContactSet held, float floorY = 0.0f);

enum class Ease { MinJerk, Smooth, Linear, In, Out };  // In: accelerating (falls, stomps); Out: decelerating
float ease(Ease e, float u);

struct Key {
    float t = 0.0f;                   // seconds from the start (strictly increasing)
    Pose pose;                        // joint rotations; root ignored except as said below
    ContactSet anchors = 0;           // points on the floor at this key
    Ease ease = Ease::MinJerk;        // timing of the segment that ends at this key
    bool flight = false;              // segment into this key is airborne: root moves ballistically
    float arc = 0.0f;                 // extra root lift at the middle of the segment (m)
    vec3 shift{0.0f};                 // root change for keys without old anchors (m)
    // Optional hand targets (world, canonical frame): wrist position and elbow direction.
    std::array<std::optional<vec3>, 2> reach;
    std::array<vec3, 2> elbowDir{vec3(0.3f, -1.0f, -0.3f), vec3(-0.3f, -1.0f, -0.3f)};
};

struct KeyTrack {
    std::vector<Key> keys;            // keys[0] = the start pose with its real root
    // Applied to every interpolated pose before the root is placed (breathing, sway, ...).
    std::function<void(Pose&, float t)> overlay;
    // Applied after the root and the pins (e.g. head looks, hand orientation).
    std::function<void(Pose&, float t)> post;
    float smoothing = 0.07f;          // Gaussian smoothing of the interpolated rotations (s)
};

// Evaluates the track at `frames` frames (fps). Frames past the last key hold it. Every frame is
// kept inside the joint ranges (clampPoseToLimits); `clamped`, when given, receives the number of
// frames where that moved some joint by more than 2 degrees (an authoring diagnostic).
std::vector<Pose> evaluate(const Skeleton& s, const KeyTrack& track, int frames, float fps, int* clamped = nullptr);

// Keeps every joint inside its anatomical range (anat::limits) by clamping its decomposed
// angles; joints already inside are left untouched. Returns the largest change (degrees).
float clampPoseToLimits(Pose& p);

// ---- authoring helpers (all angles in degrees, via the anatomical table) ----
namespace pb {
// Pelvis global orientation: pitch + = forward lean, roll + = lean to the left, yaw + = turn left.
quat pelvis(float pitch, float roll = 0.0f, float yaw = 0.0f);
void spine(Pose& p, float flex, float bend = 0.0f, float twist = 0.0f);  // whole trunk, split over 3 joints
void neck(Pose& p, float flex, float twist = 0.0f, float bend = 0.0f);   // neck + head
void leg(Pose& p, Side s, float hipFlex, float knee, float ankle = 0.0f, float hipAbd = 0.0f, float hipRot = 0.0f);
// Upper arm towards `dir` (in the chest frame: +X left, +Y up, +Z front), twisted `twist` degrees
// about itself, elbow flexed `elbow` degrees, wrist flexed `wrist` degrees.
void arm(Pose& p, Side s, const vec3& dir, float elbow, float twist = 0.0f, float wrist = 0.0f);
// Foot flat on the floor (global orientation = heading yaw, pitch + = toes up) given the rest.
void footFlat(Pose& p, Side s, float pitch = 0.0f, float heading = 0.0f);
}  // namespace pb

}  // namespace mar::synth::keys
