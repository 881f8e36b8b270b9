// Anatomical joint motions on the SMPL skeleton (DESIGN §5, last paragraph). SMPL's local
// joint frames are world-aligned in the rest T-pose, so the same anatomical motion maps to
// different axes and signs per joint and side. This is the ONE table that knows them; every
// generator builds joint rotations through it. Angles are degrees.
//
// Rest-pose facts the table encodes (Y up, facing +Z, left = +X):
//   hip/knee/ankle:  flexion about X (hip flexion -X: knee forward; knee flexion +X: shank back;
//                    ankle dorsiflexion -X: toes up); abduction about Z (left +Z, right -Z);
//                    internal rotation about Y (left -Y, right +Y).
//   spine/neck/head: flexion (forward) +X, lateral bend towards the left -Z, rotation to the left +Y.
//   shoulder:        arms start horizontal (T-pose). elevation about Z (left +Z, right -Z) raises
//                    the arm; flexion about Y (left -Y, right +Y) swings it forward.
//   elbow:           flexion about Y (left -Y, right +Y): forearm swings forward from the T-pose.
//   collar:          elevation (shrug) about Z like the shoulder.
#pragma once
#include "core/skeleton/skeleton.h"

namespace mar::anat {

enum class Dof {
    Flexion,        // + flexion, - extension
    Abduction,      // + away from the midline (legs); arm elevation for shoulder/collar
    Rotation,       // + internal rotation (limbs); + rotation to the character's left (spine, neck, head, pelvis)
    LateralBend,    // + bend towards the character's left (spine, neck, head, pelvis)
};

// World-aligned local axis (unit, signed) of `dof` at joint j. Unknown combinations give +X.
vec3 axis(int joint, Dof dof);
// Rotation of `deg` degrees of `dof` at joint j.
quat rot(int joint, Dof dof, float deg);
// Convenience: flexion, then abduction, then rotation, composed as R = Rflex * Rabd * Rrot.
quat joint3(int joint, float flexDeg, float abdDeg = 0.0f, float rotDeg = 0.0f);

// Reads a local rotation back as the three anatomical angles (inverse of joint3, via an
// Euler decomposition in the same axis order). Used by the joint-limit checks.
struct Angles {
    float flex = 0, abd = 0, rot = 0;
};
Angles decompose(int joint, const quat& q);

// Range of motion in degrees for each DOF (DESIGN §5 reference figures, with small margins for
// the shoulder's T-pose rest). A rotation is within range when its decomposed angles are.
struct Range {
    float lo, hi;
};
struct JointLimits {
    Range flex, abd, rot;
};
const JointLimits& limits(int joint);
// A rotation inside limits(joint) shrunk by `insetDeg`: unchanged when it already is, otherwise
// its decomposed angles are clamped and recomposed.
quat clampToLimits(int joint, const quat& q, float insetDeg = 1.0f);
// Names the first limit a local rotation breaks ("left_knee flexion -12 deg < 0"), or "".
// Shoulders are judged by the upper arm's direction (extension behind the frontal plane <= 60,
// adduction across the midline <= 50), since their Euler angles depend on the order.
std::string limitViolation(int joint, const quat& q, float marginDeg = 5.0f);

}  // namespace mar::anat
