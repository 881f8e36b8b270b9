#include "core/synth/pose_body.h"

#include <algorithm>

#include "core/rig/anatomy.h"
#include "core/synth/action_data.h"

namespace mar::synth::keys {

using synth::keyPoseTable;

Pose buildPose(const BodyAngles& b) {
    Pose p = Pose::rest();
    p.root = vec3(0.0f);
    p.rot[Pelvis] = pb::pelvis(b.pitch, b.roll, b.yaw);
    pb::spine(p, b.spineFlex, b.spineBend, b.spineTwist);
    pb::neck(p, b.neckFlex, b.neckTwist, b.neckBend);
    for (int i = 0; i < 2; ++i) {
        Side s = i == 0 ? Side::Left : Side::Right;
        const LegAngles& l = b.leg[i];
        pb::leg(p, s, l.hip, l.knee, l.ankle, l.abd, l.rot);
        int foot = sideJoint(s, LeftFoot);
        p.rot[foot] = anat::rot(foot, anat::Dof::Flexion, l.toe);
        const ArmAngles& a = b.arm[i];
        if (a.relaxed) relaxArm(p, s, a.swing, a.elbow);
        else pb::arm(p, s, a.dir, a.elbow, a.twist, a.wrist);
    }
    for (int i = 0; i < 2; ++i)
        if (b.leg[i].flat) pb::footFlat(p, i == 0 ? Side::Left : Side::Right, b.leg[i].footPitch, b.yaw);
    return p;
}

BodyAngles standAngles() { return keyPoseTable().get("stand"); }

BodyAngles chairSitAngles() { return keyPoseTable().get("chair_sit"); }

BodyAngles squatAngles(float d) {
    d = std::clamp(d, 0.0f, 1.0f);
    BodyAngles b;
    float knee = 118.0f * d;
    b.pitch = 24.0f * d;
    b.spineFlex = 14.0f * d;
    b.neckFlex = 4.0f - 14.0f * d;  // keep looking ahead as the trunk leans
    for (LegAngles& l : b.leg) {
        l.knee = std::max(4.0f, knee);
        l.hip = std::max(2.0f, knee + b.pitch - 26.0f * d);
        l.abd = 2.0f + 8.0f * d;
        l.rot = -4.0f - 6.0f * d;
    }
    return b;
}

BodyAngles floorSitAngles() { return keyPoseTable().get("floor_sit"); }

BodyAngles supineAngles(bool kneesUp) { return keyPoseTable().get(kneesUp ? "supine_knees_up" : "supine"); }

BodyAngles tallKneelAngles() { return keyPoseTable().get("tall_kneel"); }

BodyAngles halfKneelAngles(Side kneeling) { return keyPoseTable().get("half_kneel", kneeling); }

BodyAngles quadrupedAngles() { return keyPoseTable().get("quadruped"); }

BodyAngles plankAngles(float elbow) {
    float e = std::clamp(elbow / 90.0f, 0.0f, 1.2f);
    BodyAngles b;
    b.pitch = 68.0f + 18.0f * e;  // the body comes down level: the chest near the floor at the bottom
    b.spineFlex = 0.0f;
    b.neckFlex = -22.0f;
    for (int i = 0; i < 2; ++i) {
        LegAngles& l = b.leg[i];
        l.hip = 0.0f;
        l.knee = -1.0f;  // locked straight; bends away from the floor if anything (IK poles)
        l.ankle = 18.0f;
        l.flat = false;
        l.abd = 3.0f;
        l.rot = 0.0f;
        ArmAngles& a = b.arm[i];
        a.relaxed = false;
        a.dir = vec3(i == 0 ? 0.2f + 0.3f * e : -0.2f - 0.3f * e, -0.3f * e, 1.0f);
        a.elbow = elbow;
        a.twist = i == 0 ? -20.0f : 20.0f;
    }
    return b;
}

}  // namespace mar::synth::keys
