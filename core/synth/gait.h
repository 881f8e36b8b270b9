// The gait planner behind every stepping action (walk, run, jog, march, sneak, limp, skip,
// side steps, stairs, turning on the spot). It plans a pelvis path and a footstep schedule,
// then poses the legs with IK so planted feet stay exactly where they landed, the swing foot
// clears the floor, heels strike and toes push off. Canonical frame (start at the origin,
// facing +Z).
#pragma once
#include "core/synth/synth.h"

namespace mar::synth {

struct GaitStyle {
    float speed = 1.25f;          // m/s along the path (0 for turning on the spot)
    float cadence = 110.0f;       // steps per minute
    float swingFrac = 0.38f;      // swing duration / stride duration (>0.5 gives a flight phase)
    float clearance = 0.07f;      // ankle lift above its stance height at mid-swing (m)
    float pelvisDrop = 0.045f;    // mean pelvis lowering from standing height (m)
    float bob = 0.018f;           // pelvis vertical oscillation amplitude (m)
    float trunkLean = 4.0f;       // forward trunk lean (deg)
    float armSwing = 18.0f;       // shoulder swing amplitude (deg)
    float elbowBase = 18.0f;      // elbow flexion (deg)
    float elbowSwing = 10.0f;
    float heelStrike = 14.0f;     // toes-up pitch at landing (deg)
    float toeOff = 28.0f;         // heel-off pitch before lift (deg)
    float stepWidth = 0.085f;     // lateral foot offset from the path (m)
    float kneeLift = 0.0f;        // extra knee lift in swing (march), metres of ankle height
    float rise = 0.0f;            // height gained per step (stairs, m)
    float limp = 0.0f;            // 0..1, shortens the stance of one leg
    float swingKnee = 55.0f;      // knee flexion the swing leg reaches at least (deg; running folds the heel up)
    float pelvisYaw = 8.5f;       // pelvis transverse rotation amplitude (deg)
    float shoulderYaw = 6.0f;     // shoulder-line rotation amplitude, against the pelvis (deg)
    float speedSurge = 0.26f;     // root speed variation within a step (fraction of cruise, +/-)
    float armBack = 0.0f;         // arm swing centre behind the body (deg; runners swing further back)
    // Where in the swing the knee fold peaks (0..1; 0 = 0.36 with a flight phase, else 0.3). A later
    // peak leaves the knee more frames to extend before the strike: the joint-rate bound lagged a
    // fast extension and the landing foot slid.
    float swingFoldPeak = 0.0f;
    float strikeKnee = 4.0f;      // knee flexion a landing foot keeps at least (deg): the pelvis lowers to reach
    Side limpSide = Side::Right;
};

enum class MoveDir { Forward, Backward, Left, Right };

struct GaitPlan {
    GaitStyle style;
    MoveDir dir = MoveDir::Forward;
    float turnRate = 0.0f;        // path curvature: heading change per metre (rad/m), + = left
    float turnTotal = 0.0f;       // for turning on the spot: total heading change (rad), + = left
    float pathTurn = 0.0f;        // heading change spread evenly along the whole path (circles), rad
    int steps = -1;               // footsteps excluding the closing step; -1 = fill the duration
    bool firstLeft = true;
};

// Poses ctx.frames frames of gait into m (legs, pelvis, spine counter-rotation, arm swing)
// and fills m.contacts from the schedule.
void generateGait(GenContext& ctx, const GaitPlan& plan, Motion& m);

}  // namespace mar::synth
