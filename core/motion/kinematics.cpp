#include "core/motion/kinematics.h"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace mar {

JointMatrices forwardKinematics(const Skeleton& s, const Pose& p) {
    JointMatrices g;
    for (int j = 0; j < kNumJoints; ++j) {
        mat4 local = glm::mat4_cast(p.rot[j]);
        vec3 t = j == 0 ? p.root : s.offsets[j];
        local[3] = vec4(t, 1.0f);
        g[j] = j == 0 ? local : g[jointParent(j)] * local;
    }
    return g;
}

JointPositions jointPositions(const Skeleton& s, const Pose& p) {
    JointPositions pos;
    std::array<quat, kNumJoints> gr;
    for (int j = 0; j < kNumJoints; ++j) {
        int par = jointParent(j);
        if (par < 0) {
            gr[j] = p.rot[0];
            pos[j] = p.root;
        } else {
            gr[j] = gr[par] * p.rot[j];
            pos[j] = pos[par] + gr[par] * s.offsets[j];
        }
    }
    return pos;
}

std::array<quat, kNumJoints> globalRotations(const Pose& p) {
    std::array<quat, kNumJoints> gr;
    for (int j = 0; j < kNumJoints; ++j) gr[j] = j == 0 ? p.rot[0] : gr[jointParent(j)] * p.rot[j];
    return gr;
}

JointMatrices skinningMatrices(const Skeleton& s, const Pose& p) {
    JointMatrices g = forwardKinematics(s, p);
    auto rest = s.restPositions();
    for (int j = 0; j < kNumJoints; ++j) g[j] = g[j] * glm::translate(mat4(1.0f), -rest[j]);
    return g;
}

std::vector<JointPositions> motionJointPositions(const Motion& m) {
    std::vector<JointPositions> out;
    out.reserve(m.frames.size());
    for (const Pose& p : m.frames) out.push_back(jointPositions(m.skeleton, p));
    return out;
}

namespace {
// Rotation taking unit vector u onto unit vector v along the shortest arc.
quat rotationBetween(const vec3& u, const vec3& v) {
    float d = glm::clamp(glm::dot(u, v), -1.0f, 1.0f);
    if (d > 0.999999f) return quat(1, 0, 0, 0);
    vec3 axis = glm::cross(u, v);
    if (glm::length(axis) < 1e-6f) {  // opposite: any perpendicular axis
        axis = glm::cross(u, vec3(1, 0, 0));
        if (glm::length(axis) < 1e-6f) axis = glm::cross(u, vec3(0, 1, 0));
    }
    return glm::angleAxis(std::acos(d), glm::normalize(axis));
}
}  // namespace

float solveTwoBoneIK(const Skeleton& s, Pose& p, int a, int b, int c, const vec3& target, const vec3& pole) {
    if (jointParent(b) != a || jointParent(c) != b || !isFinite(target)) return INFINITY;
    auto gr = globalRotations(p);
    auto pos = jointPositions(s, p);
    vec3 pa = pos[a], pb = pos[b], pc = pos[c];
    float lab = glm::length(pb - pa), lbc = glm::length(pc - pb);
    if (lab < 1e-6f || lbc < 1e-6f) return glm::length(target - pc);
    vec3 toT = target - pa;
    float lat = glm::clamp(glm::length(toT), std::fabs(lab - lbc) + 1e-4f, (lab + lbc) * 0.9999f);

    // 1) Set the middle angle by law of cosines: rotate b about the chain's bend axis.
    vec3 ab = glm::normalize(pb - pa), bc = glm::normalize(pc - pb);
    float cur = std::acos(glm::clamp(glm::dot(ab, bc), -1.0f, 1.0f));         // current bend
    float cosInner = glm::clamp((lab * lab + lbc * lbc - lat * lat) / (2 * lab * lbc), -1.0f, 1.0f);
    float want = kPi - std::acos(cosInner);                                     // desired bend
    vec3 axis = glm::cross(ab, bc);
    if (glm::length(axis) < 1e-6f) {                                            // straight chain: bend towards pole
        axis = glm::cross(ab, pole);
        if (glm::length(axis) < 1e-6f) axis = glm::cross(ab, vec3(1, 0, 0));
    }
    axis = glm::normalize(axis);
    quat bend = glm::angleAxis(want - cur, axis);                               // world-space delta at b
    p.rot[b] = normalizeSafe(glm::inverse(gr[a]) * bend * gr[b]);

    // 2) Swing a so that c lies on the line a -> target.
    pos = jointPositions(s, p);
    gr = globalRotations(p);
    vec3 dirC = pos[c] - pa, dirT = target - pa;
    if (glm::length(dirC) > 1e-6f && glm::length(dirT) > 1e-6f) {
        quat swing = rotationBetween(glm::normalize(dirC), glm::normalize(dirT));
        quat parentG = a == 0 ? quat(1, 0, 0, 0) : gr[jointParent(a)];
        p.rot[a] = normalizeSafe(glm::inverse(parentG) * swing * gr[a]);
    }

    // 3) Twist about a -> target so the middle joint points towards the pole.
    pos = jointPositions(s, p);
    gr = globalRotations(p);
    vec3 axisT = glm::normalize(target - pa);
    vec3 mid = pos[b] - pa;
    vec3 midPerp = mid - glm::dot(mid, axisT) * axisT;
    vec3 polePerp = pole - glm::dot(pole, axisT) * axisT;
    if (glm::length(midPerp) > 1e-6f && glm::length(polePerp) > 1e-6f) {
        midPerp = glm::normalize(midPerp);
        polePerp = glm::normalize(polePerp);
        float ang = std::atan2(glm::dot(glm::cross(midPerp, polePerp), axisT), glm::dot(midPerp, polePerp));
        quat twist = glm::angleAxis(ang, axisT);
        quat parentG = a == 0 ? quat(1, 0, 0, 0) : gr[jointParent(a)];
        p.rot[a] = normalizeSafe(glm::inverse(parentG) * twist * gr[a]);
    }
    return glm::length(jointPositions(s, p)[c] - target);
}

}  // namespace mar
