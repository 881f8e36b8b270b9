// Forward kinematics and analytic two-bone IK on the SMPL skeleton.
#pragma once
#include <array>

#include "core/motion/motion.h"

namespace mar {

using JointMatrices = std::array<mat4, kNumJoints>;
using JointPositions = std::array<vec3, kNumJoints>;

// Global joint transforms: G[0] = T(root) R0, G[j] = G[parent] T(offset_j) R_j.
JointMatrices forwardKinematics(const Skeleton& s, const Pose& p);
JointPositions jointPositions(const Skeleton& s, const Pose& p);
// Global joint rotations only (cheaper than full matrices).
std::array<quat, kNumJoints> globalRotations(const Pose& p);
// Both in one pass, bit-identical to jointPositions and globalRotations (same operations).
void poseFK(const Skeleton& s, const Pose& p, JointPositions& pos, std::array<quat, kNumJoints>& rot);

// Skinning matrices: G[j] * inverse(restGlobal[j]); rest globals are pure translations (SMPL).
JointMatrices skinningMatrices(const Skeleton& s, const Pose& p);

// Positions of every joint for every frame of a motion.
std::vector<JointPositions> motionJointPositions(const Motion& m);

// Analytic two-bone IK for the chain a (e.g. hip) -> b (knee) -> c (ankle), where b is a's child
// and c is b's child. Rotates a and b (local rotations in `p`) so that c reaches `target` as
// closely as the bone lengths allow; `pole` is a world direction the middle joint bends towards.
// Unreachable targets straighten the chain towards them (clamped just short of full extension).
// Returns the remaining distance from c to the target, metres.
float solveTwoBoneIK(const Skeleton& s, Pose& p, int a, int b, int c, const vec3& target, const vec3& pole);

// The same for a hinge middle joint (knee, elbow): b only rotates about `hingeAxisLocal` (its
// local axis, unit), by an angle in [minDeg, maxDeg] chosen so a->c has the target length; a then
// swings and twists so c reaches the target with the bend plane facing `pole`.
float solveTwoBoneIKHinge(const Skeleton& s, Pose& p, int a, int b, int c, const vec3& target, const vec3& pole,
                          const vec3& hingeAxisLocal, float minDeg, float maxDeg);

}  // namespace mar
