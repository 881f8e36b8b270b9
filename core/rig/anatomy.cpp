#include "core/rig/anatomy.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/gtx/euler_angles.hpp>

namespace mar::anat {
namespace {

enum class Kind { Leg, Knee, Ankle, Toe, Axial, Shoulder, Elbow, Collar, Wrist, Pelvis };

Kind kindOf(int j) {
    switch (j) {
        case LeftHip: case RightHip: return Kind::Leg;
        case LeftKnee: case RightKnee: return Kind::Knee;
        case LeftAnkle: case RightAnkle: return Kind::Ankle;
        case LeftFoot: case RightFoot: return Kind::Toe;
        case LeftShoulder: case RightShoulder: return Kind::Shoulder;
        case LeftElbow: case RightElbow: return Kind::Elbow;
        case LeftCollar: case RightCollar: return Kind::Collar;
        case LeftWrist: case RightWrist: case LeftHand: case RightHand: return Kind::Wrist;
        case Pelvis: return Kind::Pelvis;
        default: return Kind::Axial;  // spine1-3, neck, head
    }
}

bool isLeft(int j) {
    switch (j) {
        case LeftHip: case LeftKnee: case LeftAnkle: case LeftFoot: case LeftCollar: case LeftShoulder:
        case LeftElbow: case LeftWrist: case LeftHand: return true;
        default: return false;
    }
}

}  // namespace

vec3 axis(int j, Dof d) {
    const float s = isLeft(j) ? 1.0f : -1.0f;  // mirror sign for sided joints
    switch (kindOf(j)) {
        case Kind::Leg:
            if (d == Dof::Flexion) return {-1, 0, 0};
            if (d == Dof::Abduction) return {0, 0, s};
            if (d == Dof::Rotation) return {0, -s, 0};
            return {0, 0, s};
        case Kind::Knee:
            if (d == Dof::Flexion) return {1, 0, 0};
            if (d == Dof::Rotation) return {0, -s, 0};
            return {0, 0, s};
        case Kind::Ankle:
        case Kind::Toe:
            if (d == Dof::Flexion) return {-1, 0, 0};   // dorsiflexion (toes up) positive
            if (d == Dof::Abduction) return {0, 0, s};  // eversion-ish
            return {0, -s, 0};
        case Kind::Shoulder:
        case Kind::Collar:
            if (d == Dof::Flexion) return {0, -s, 0};
            if (d == Dof::Abduction) return {0, 0, s};  // elevation from the T-pose
            return {-s, 0, 0};                          // internal rotation about the arm's axis
        case Kind::Elbow:
            if (d == Dof::Flexion) return {0, -s, 0};
            if (d == Dof::Abduction) return {0, 0, s};
            return {-s, 0, 0};                          // forearm pronation about its axis
        case Kind::Wrist:
            if (d == Dof::Flexion) return {0, 0, -s};   // palm (down in T-pose) flexes downwards
            if (d == Dof::Abduction) return {0, -s, 0};
            return {-s, 0, 0};
        case Kind::Axial:
        case Kind::Pelvis:
            if (d == Dof::Flexion) return {1, 0, 0};
            if (d == Dof::Rotation) return {0, 1, 0};
            return {0, 0, -1};                          // lateral bend towards the left
    }
    return {1, 0, 0};
}

quat rot(int j, Dof d, float deg) { return glm::angleAxis(deg2rad(deg), axis(j, d)); }

quat joint3(int j, float flexDeg, float abdDeg, float rotDeg) {
    return rot(j, Dof::Flexion, flexDeg) * rot(j, Dof::Abduction, abdDeg) * rot(j, Dof::Rotation, rotDeg);
}

Angles decompose(int j, const quat& q) {
    // Express q in the anatomical basis (flex axis, abd axis, rot axis) and take the Euler
    // angles of the same order as joint3 (intrinsic flex, then abd, then rot).
    vec3 a = axis(j, Dof::Flexion), b = axis(j, Dof::Abduction), c = axis(j, Dof::Rotation);
    mat3 basis(a, b, c);  // columns: anatomical axes in the local frame
    float det = glm::determinant(basis);
    if (std::fabs(det) < 0.5f) return {};
    mat3 m = glm::transpose(basis) * glm::mat3_cast(normalizeSafe(q)) * basis;
    if (det < 0) {  // left-handed basis: flip the third axis back
        mat3 f(1.0f);
        f[2][2] = -1.0f;
        m = f * m * f;
    }
    float t1 = 0, t2 = 0, t3 = 0;
    glm::extractEulerAngleXYZ(mat4(m), t1, t2, t3);
    Angles out{rad2deg(t1), rad2deg(t2), rad2deg(t3)};
    if (det < 0) out.rot = -out.rot;
    return out;
}

const JointLimits& limits(int j) {
    static const JointLimits leg{{-30, 125}, {-30, 50}, {-45, 45}};
    static const JointLimits knee{{-2, 140}, {-10, 10}, {-30, 30}};
    // Dorsiflexion 35 (DESIGN's 20 is the passive range standing; deep squats and kneeling on
    // tucked toes load the ankle to 35-40).
    static const JointLimits ankle{{-50, 35}, {-25, 25}, {-30, 30}};
    static const JointLimits toe{{-30, 70}, {-15, 15}, {-15, 15}};     // toes extend far when the heel rises
    static const JointLimits spine{{-30, 45}, {-30, 30}, {-30, 30}};    // per spine joint (three share the trunk range)
    static const JointLimits neck{{-45, 50}, {-40, 40}, {-70, 70}};
    static const JointLimits shoulder{{-60, 180}, {-100, 95}, {-95, 95}};  // elevation from T-pose: -90 = arm down
    static const JointLimits elbow{{-5, 150}, {-20, 20}, {-90, 90}};
    static const JointLimits collar{{-25, 25}, {-15, 30}, {-20, 20}};
    static const JointLimits wrist{{-90, 90}, {-35, 35}, {-90, 90}};  // palms flat on the floor need 90
    static const JointLimits pelvis{{-180, 180}, {-180, 180}, {-180, 180}};
    switch (kindOf(j)) {
        case Kind::Leg: return leg;
        case Kind::Knee: return knee;
        case Kind::Ankle: return ankle;
        case Kind::Toe: return toe;
        case Kind::Shoulder: return shoulder;
        case Kind::Elbow: return elbow;
        case Kind::Collar: return collar;
        case Kind::Wrist: return wrist;
        case Kind::Pelvis: return pelvis;
        case Kind::Axial: return (j == Neck || j == Head) ? neck : spine;
    }
    return pelvis;
}

std::string limitViolation(int j, const quat& q, float margin) {
    if (j == Pelvis) return "";
    if (kindOf(j) == Kind::Shoulder) {
        // The shoulder is a ball joint whose Euler angles depend on the order; judge it by where
        // the upper arm points in the torso frame: not more than 60 degrees behind the frontal
        // plane (extension) and not more than 50 degrees across the midline (adduction).
        float side = isLeft(j) ? 1.0f : -1.0f;
        vec3 d = normalizeSafe(q) * vec3(side, 0, 0);
        char buf[128];
        if (d.z < -std::sin(deg2rad(60.0f + margin))) {
            std::snprintf(buf, sizeof buf, "%s extension %.0f deg beyond 60", jointName(j), rad2deg(std::asin(-d.z)));
            return buf;
        }
        if (d.x * side < -std::sin(deg2rad(50.0f + margin))) {
            std::snprintf(buf, sizeof buf, "%s adduction %.0f deg across the midline", jointName(j), rad2deg(std::asin(-d.x * side)));
            return buf;
        }
        return "";
    }
    Angles a = decompose(j, q);
    const JointLimits& l = limits(j);
    auto check = [&](float v, Range r, const char* what) -> std::string {
        if (v < r.lo - margin || v > r.hi + margin) {
            char buf[128];
            std::snprintf(buf, sizeof buf, "%s %s %.0f deg outside [%.0f, %.0f]", jointName(j), what, v, r.lo, r.hi);
            return buf;
        }
        return "";
    };
    if (auto s = check(a.flex, l.flex, "flexion"); !s.empty()) return s;
    if (auto s = check(a.abd, l.abd, "abduction"); !s.empty()) return s;
    return check(a.rot, l.rot, "rotation");
}

quat clampToLimits(int j, const quat& q, float inset) {
    if (j <= 0 || j >= kNumJoints) return q;
    Angles a = decompose(j, q);
    const JointLimits& l = limits(j);
    auto cl = [&](float v, Range r) { return std::clamp(v, r.lo + inset, r.hi - inset); };
    Angles c{cl(a.flex, l.flex), cl(a.abd, l.abd), cl(a.rot, l.rot)};
    if (c.flex == a.flex && c.abd == a.abd && c.rot == a.rot) return q;
    return joint3(j, c.flex, c.abd, c.rot);
}

}  // namespace mar::anat
