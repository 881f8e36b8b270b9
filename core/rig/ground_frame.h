// Ground frames: a heading (yaw about +Y) and a position on the floor. Models and edits work in
// the canonical frame of a pose (its pelvis above the origin, facing +Z) and put the result back
// with the same frame; the composer places canonical clips where the body is (TEACH alignment).
#pragma once
#include "core/motion/motion.h"

namespace mar::rig {

struct GroundFrame {
    float heading = 0.0f;   // radians about +Y (headingOf of the pelvis rotation)
    vec3 origin{0.0f};      // on the floor: only x and z are used
    // The pose's own frame: its heading and its pelvis' ground position.
    static GroundFrame of(const Pose& p);
    // The frame that puts `local`'s ground position and heading onto `target`'s.
    static GroundFrame aligning(const Pose& local, const Pose& target);
    Pose toLocal(const Pose& world) const;  // the pelvis rotation and root, into the frame
    Pose toWorld(const Pose& local) const;  // and back
};

// The pose in its own canonical frame: pelvis above the origin, facing +Z, height kept.
Pose canonicalPose(const Pose& world);

}  // namespace mar::rig
