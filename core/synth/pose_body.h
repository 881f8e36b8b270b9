// Whole-body key poses described in anatomical angles (degrees), the vocabulary the lower-body
// and floor actions are authored in. A BodyAngles is turned into joint rotations through the
// anatomical table (anat::), so every angle here means what its name says on both sides:
// hip/knee/ankle flexion (+ knee forward / shank back / toes up), pelvis pitch (+ forward lean),
// roll (+ lean to the character's left), arm directions in the chest frame (+X left, +Y up,
// +Z front). Canonical frame: facing +Z.
#pragma once
#include "core/synth/pose_keys.h"

namespace mar::synth::keys {

struct LegAngles {
    float hip = 2.0f, knee = 4.0f, ankle = 2.0f, abd = 2.0f, rot = -4.0f;
    bool flat = true;          // foot flat on the floor (ankle computed, `ankle` ignored)
    float footPitch = 0.0f;    // with flat: + toes up, - heel up (on the ball)
    float toe = 0.0f;          // toe (ball) joint: + toes bent up (tucked when kneeling)
};
struct ArmAngles {
    bool relaxed = true;       // hanging at the side (dir/elbow ignored except swing)
    vec3 dir{0.25f, -1.0f, 0.0f};
    float elbow = 12.0f, twist = 0.0f, wrist = 6.0f;
    float swing = 0.0f;        // relaxed arms: forward swing, degrees
};
struct BodyAngles {
    float pitch = 0.0f, roll = 0.0f, yaw = 0.0f;
    float spineFlex = 0.0f, spineBend = 0.0f, spineTwist = 0.0f;
    float neckFlex = 4.0f, neckTwist = 0.0f, neckBend = 0.0f;
    LegAngles leg[2];          // [0] left, [1] right
    ArmAngles arm[2];
    LegAngles& L(Side s) { return leg[s == Side::Right ? 1 : 0]; }
    ArmAngles& A(Side s) { return arm[s == Side::Right ? 1 : 0]; }
};

// Joint rotations for the angles (root at the origin; the key evaluator places it).
Pose buildPose(const BodyAngles& b);

// Stock postures (facing +Z), read from assets/actions/key_poses.json. `side` picks the leading /
// kneeling leg where it matters. Squat and plank are formulas of their depth and stay code.
BodyAngles standAngles();
BodyAngles chairSitAngles();                       // hips/knees ~90 deg, trunk upright
BodyAngles squatAngles(float depth);               // depth 0..1 -> knee 0..118 deg, heels down
BodyAngles floorSitAngles();                       // on the floor, knees up, hands behind on the floor
BodyAngles supineAngles(bool kneesUp);             // lying on the back
BodyAngles tallKneelAngles();                      // both knees on the floor, trunk upright
BodyAngles halfKneelAngles(Side kneeling);         // one knee down, other foot flat in front
BodyAngles quadrupedAngles();                      // hands and knees
BodyAngles plankAngles(float elbow);               // push-up position, elbow 0 = arms straight

}  // namespace mar::synth::keys
