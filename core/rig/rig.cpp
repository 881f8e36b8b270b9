#include "core/rig/rig.h"

#include "core/rig/blend.h"

#include <algorithm>
#include <cmath>

#include "core/rig/anatomy.h"
#include "core/rig/leg_fk.h"

namespace mar::rig {

float clamp01(float t) { return std::clamp(std::isfinite(t) ? t : 0.0f, 0.0f, 1.0f); }
float minJerk(float t) {
    t = clamp01(t);
    return t * t * t * (10.0f + t * (-15.0f + 6.0f * t));
}
float smooth(float t) {
    t = clamp01(t);
    return t * t * (3.0f - 2.0f * t);
}
float envelope(float t, float a0, float a1, float r0, float r1) {
    float in = a1 > a0 ? minJerk((t - a0) / (a1 - a0)) : (t >= a0 ? 1.0f : 0.0f);
    float out = r1 > r0 ? 1.0f - minJerk((t - r0) / (r1 - r0)) : (t <= r0 ? 1.0f : 0.0f);
    return std::min(in, out);
}
float window(float t, float a, float b, float r) { return envelope(t, a, a + r, b - r, b); }

float keyframes(float t, std::initializer_list<std::pair<float, float>> keys) {
    if (keys.size() == 0) return 0.0f;
    const auto* k = keys.begin();
    if (t <= k->first) return k->second;
    for (const auto* n = k + 1; n != keys.end(); ++k, ++n) {
        if (t <= n->first) {
            float span = n->first - k->first;
            float w = span > 1e-6f ? minJerk((t - k->first) / span) : 1.0f;
            return k->second + (n->second - k->second) * w;
        }
    }
    return (keys.end() - 1)->second;
}

float liftBump(float phi, float peakAt) {
    phi = clamp01(phi);
    // Warp w = phi + a phi (1 - phi) puts w = 0.5 at phi = peakAt; then 16 w^2 (1-w)^2.
    float pk = std::clamp(peakAt, 0.2f, 0.8f);
    float a = (0.5f - pk) / (pk * (1.0f - pk));
    float w = clamp01(phi + a * phi * (1.0f - phi));
    return 16.0f * w * w * (1.0f - w) * (1.0f - w);
}

float Variation::uniform(float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); }
float Variation::jitter(float c, float s) { return c * (1.0f + uniform(-s, s)); }
void Variation::roll() {
    amp = uniform(0.86f, 1.14f);
    tempo = uniform(0.9f, 1.1f);
    asym = uniform(-1.0f, 1.0f);
    phase = uniform(0.0f, 1.0f);
}

const char* postureName(Posture p) {
    switch (p) {
        case Posture::Standing: return "standing";
        case Posture::Sitting: return "sitting";
        case Posture::Crouching: return "crouching";
        case Posture::Kneeling: return "kneeling";
        case Posture::Lying: return "lying";
    }
    return "?";
}

Posture classifyPosture(const Skeleton& s, const Pose& p) {
    auto j = jointPositions(s, p);
    float h0 = s.offsets[0].y;
    float floorY = std::min(j[LeftAnkle].y, j[RightAnkle].y) - s.restPositions()[LeftAnkle].y;
    float h = (j[Pelvis].y - floorY) / std::max(h0, 0.1f);
    vec3 trunk = j[Neck] - j[Pelvis];
    float trunkUp = glm::length(trunk) > 1e-6f ? glm::normalize(trunk).y : 1.0f;
    if (trunkUp < 0.45f && h < 0.45f) return Posture::Lying;
    float kneeLow = std::min(j[LeftKnee].y, j[RightKnee].y) - floorY;
    if (kneeLow < 0.14f * h0 / 0.95f && h < 0.75f) return Posture::Kneeling;
    if (h > 0.82f) return Posture::Standing;
    // Thighs horizontal with the pelvis behind the knees: sitting; else a crouch/squat.
    vec3 thighL = j[LeftKnee] - j[LeftHip], thighR = j[RightKnee] - j[RightHip];
    float thighFlat = 0.5f * (std::fabs(glm::normalize(thighL).y) + std::fabs(glm::normalize(thighR).y));
    if (h > 0.45f && thighFlat < 0.45f) return Posture::Sitting;
    return Posture::Crouching;
}

int sideJoint(Side s, int leftJoint) { return s == Side::Right ? mirrorJoint(leftJoint) : leftJoint; }

SolePoints solePoints(const Skeleton& s, const JointPositions& j, const std::array<quat, kNumJoints>& g, Side side) {
    int ankle = sideJoint(side, LeftAnkle), foot = sideJoint(side, LeftFoot);
    // Rest heights of the ankle and the ball above the soles (the chain pelvis-hip-knee-ankle).
    float ankleY = s.offsets[0].y + s.offsets[ankle - 6].y + s.offsets[ankle - 3].y + s.offsets[ankle].y;
    float footY = ankleY + s.offsets[foot].y;
    float len = glm::length(s.offsets[foot]);
    SolePoints sp;
    sp.heel = j[ankle] + g[ankle] * vec3(0.0f, -ankleY, -0.45f * len);
    sp.toe = j[foot] + g[foot] * vec3(0.0f, -footY, 0.4f * len);
    return sp;
}

SolePoints solePoints(const Skeleton& s, const Pose& p, Side side) {
    JointPositions j;
    std::array<quat, kNumJoints> g;
    legChainFK(s, p, j, g);
    return solePoints(s, j, g, side);
}

float lowestSole(const Skeleton& s, const Pose& p) {
    JointPositions j;
    std::array<quat, kNumJoints> g;
    legChainFK(s, p, j, g);
    float low = 1e9f;
    for (Side sd : {Side::Left, Side::Right}) {
        SolePoints sp = solePoints(s, j, g, sd);
        low = std::min({low, sp.heel.y, sp.toe.y});
    }
    return low;
}

void setFootOrientation(Pose& p, Side side, float heading, float pitchDeg, float rollDeg) {
    int ankle = sideJoint(side, LeftAnkle), knee = sideJoint(side, LeftKnee);
    auto g = globalRotations(p);
    quat want = yawRotation(heading) * glm::angleAxis(deg2rad(-pitchDeg), vec3(1, 0, 0)) *
                glm::angleAxis(deg2rad(rollDeg), vec3(0, 0, 1));
    p.rot[ankle] = normalizeSafe(glm::inverse(g[knee]) * want);
}

float legIK(const Skeleton& s, Pose& p, Side side, const vec3& ankle, const vec3& kneeDir) {
    int hip = sideJoint(side, LeftHip);
    return solveTwoBoneIKHinge(s, p, hip, hip + 3, hip + 6, ankle, kneeDir, anat::axis(hip + 3, anat::Dof::Flexion), 0.0f, 140.0f);
}

float armIK(const Skeleton& s, Pose& p, Side side, const vec3& wrist, const vec3& elbowDir) {
    int sh = sideJoint(side, LeftShoulder);
    return solveTwoBoneIKHinge(s, p, sh, sh + 2, sh + 4, wrist, elbowDir, anat::axis(sh + 2, anat::Dof::Flexion), 0.0f, 150.0f);
}

void setHandDirection(const Skeleton& s, Pose& p, Side side, const vec3& dir) {
    int wr = sideJoint(side, LeftWrist), hand = sideJoint(side, LeftHand);
    if (glm::length(dir) < 1e-6f) return;
    auto g = globalRotations(p);
    vec3 cur = glm::normalize(g[wr] * s.offsets[hand]);
    vec3 want = glm::normalize(dir);
    float d = glm::clamp(glm::dot(cur, want), -1.0f, 1.0f);
    vec3 ax = glm::cross(cur, want);
    if (glm::length(ax) < 1e-6f) return;
    float ang = std::min(std::acos(d), deg2rad(70.0f));  // wrists bend ~70 degrees at most
    quat delta = glm::angleAxis(ang, glm::normalize(ax));
    int elbow = sideJoint(side, LeftElbow);
    p.rot[wr] = normalizeSafe(glm::inverse(g[elbow]) * delta * g[wr]);
}

mat4 jointWorldMatrix(const Skeleton& s, const Pose& p, int j) {
    int chain[kNumJoints];
    int n = 0;
    for (int k = j; k >= 0; k = kJointParents[k]) chain[n++] = k;
    mat4 g(1.0f);
    for (int i = n - 1; i >= 0; --i) {
        const int k = chain[i];
        mat4 local = glm::mat4_cast(p.rot[k]);
        local[3] = vec4(k == 0 ? p.root : s.offsets[k], 1.0f);
        g = k == 0 ? local : g * local;
    }
    return g;
}

quat jointWorldRotation(const Pose& p, int j) {
    int chain[kNumJoints];
    int n = 0;
    for (int k = j; k >= 0; k = kJointParents[k]) chain[n++] = k;
    quat g = p.rot[0];
    for (int i = n - 2; i >= 0; --i) g = g * p.rot[chain[i]];
    return g;
}

mat4 chestFrame(const Skeleton& s, const Pose& p) { return jointWorldMatrix(s, p, Spine3); }

vec3 inChest(const Skeleton& s, const Pose& p, const vec3& local) { return vec3(chestFrame(s, p) * vec4(local, 1.0f)); }

void relaxArm(Pose& p, Side side, float swingDeg, float elbowDeg) {
    int col = sideJoint(side, LeftCollar), sh = col + 3, el = sh + 2, wr = el + 2;
    p.rot[col] = quat(1, 0, 0, 0);
    p.rot[sh] = glm::angleAxis(deg2rad(-swingDeg), vec3(1, 0, 0)) * anat::rot(sh, anat::Dof::Abduction, -76.0f);
    p.rot[el] = anat::rot(el, anat::Dof::Flexion, elbowDeg);
    p.rot[wr] = anat::rot(wr, anat::Dof::Flexion, 6.0f);
}

Pose neutralStance(const Skeleton& s) {
    Pose p = Pose::rest(s);
    relaxArm(p, Side::Left);
    relaxArm(p, Side::Right);
    for (Side sd : {Side::Left, Side::Right}) {
        int hip = sideJoint(sd, LeftHip);
        p.rot[hip] = anat::joint3(hip, 2.0f, 2.0f, -4.0f);
        p.rot[hip + 3] = anat::rot(hip + 3, anat::Dof::Flexion, 4.0f);
        p.rot[hip + 6] = anat::rot(hip + 6, anat::Dof::Flexion, 2.0f);
    }
    p.rot[Neck] = anat::rot(Neck, anat::Dof::Flexion, 4.0f);
    p.root.y -= lowestSole(s, p);
    return p;
}

void copyParts(Pose& dst, const Pose& src, PartSet parts) { blendInto(dst, src, JointWeights::of(parts)); }

}  // namespace mar::rig
