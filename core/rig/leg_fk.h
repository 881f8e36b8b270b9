// Forward kinematics of the leg chains only, for the per-frame sole queries (contacts, ground
// clamp, foot locking), which read nothing above the pelvis.
#pragma once
#include "core/motion/kinematics.h"

namespace mar::rig {

// Fills pos/rot of the pelvis, hips, knees, ankles and feet, with the same operations in the same
// order as jointPositions / globalRotations (so the values are bit-identical); other entries are
// left untouched. A third of a full 24-joint pass.
inline void legChainFK(const Skeleton& s, const Pose& p, JointPositions& pos, std::array<quat, kNumJoints>& rot) {
    rot[Pelvis] = p.rot[Pelvis];
    pos[Pelvis] = p.root;
    for (int j : {LeftHip, RightHip, LeftKnee, RightKnee, LeftAnkle, RightAnkle, LeftFoot, RightFoot}) {
        int par = kJointParents[j];  // each listed after its parent
        rot[j] = rot[par] * p.rot[j];
        pos[j] = pos[par] + rot[par] * s.offsets[j];
    }
}

}  // namespace mar::rig
