#include "core/motion/kinematics.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace mar {

JointMatrices forwardKinematics(const Skeleton& s, const Pose& p) {
    JointMatrices g;
    for (int j = 0; j < kNumJoints; ++j) {
        mat4 local = glm::mat4_cast(p.rot[j]);
        vec3 t = j == 0 ? p.root : s.offsets[j];
        local[3] = vec4(t, 1.0f);
        g[j] = j == 0 ? local : g[kJointParents[j]] * local;
    }
    return g;
}

JointPositions jointPositions(const Skeleton& s, const Pose& p) {
    JointPositions pos;
    std::array<quat, kNumJoints> gr;
    for (int j = 0; j < kNumJoints; ++j) {
        int par = kJointParents[j];
        if (par < 0) {
            gr[j] = p.rot[0];
            pos[j] = p.root;
        } else {
            if (kJointHasChildren[j]) gr[j] = gr[par] * p.rot[j];  // a leaf's rotation moves no joint
            pos[j] = pos[par] + gr[par] * s.offsets[j];
        }
    }
    return pos;
}

std::array<quat, kNumJoints> globalRotations(const Pose& p) {
    std::array<quat, kNumJoints> gr;
    for (int j = 0; j < kNumJoints; ++j) gr[j] = j == 0 ? p.rot[0] : gr[kJointParents[j]] * p.rot[j];
    return gr;
}

void poseFK(const Skeleton& s, const Pose& p, JointPositions& pos, std::array<quat, kNumJoints>& rot) {
    rot[0] = p.rot[0];
    pos[0] = p.root;
    for (int j = 1; j < kNumJoints; ++j) {
        int par = kJointParents[j];
        rot[j] = rot[par] * p.rot[j];
        pos[j] = pos[par] + rot[par] * s.offsets[j];
    }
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
// World position and rotation of joint j and its ancestors only (IK touches one chain, so a
// full 24-joint FK per step is wasted work). Entries of other joints are left untouched.
void chainFK(const Skeleton& s, const Pose& p, int j, JointPositions& pos, std::array<quat, kNumJoints>& rot) {
    int chain[kNumJoints];
    int n = 0;
    for (int k = j; k >= 0; k = kJointParents[k]) chain[n++] = k;
    for (int i = n - 1; i >= 0; --i) {
        int k = chain[i], par = kJointParents[k];
        if (par < 0) {
            rot[k] = p.rot[0];
            pos[k] = p.root;
        } else {
            rot[k] = rot[par] * p.rot[k];
            pos[k] = pos[par] + rot[par] * s.offsets[k];
        }
    }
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

namespace {
// The three joints a -> b -> c of a solve above a's parent, whose world rotation and position stay
// fixed while the solver edits a and b: its FK runs once, each re-evaluation redoes a, b and c
// only, with the same operations in the same order as chainFK (so the values are bit-identical).
struct Limb {
    const Skeleton& s;
    const Pose& p;
    int a, b, c;
    quat parentG{1, 0, 0, 0};  // identity for the root, as aimChain's parentG
    vec3 pa{0.0f};
    Limb(const Skeleton& sk, const Pose& pose, int ja, int jb, int jc) : s(sk), p(pose), a(ja), b(jb), c(jc) {
        const int par = kJointParents[a];
        if (par < 0) {
            pa = p.root;
            return;
        }
        JointPositions pos;
        std::array<quat, kNumJoints> rot;
        chainFK(s, p, par, pos, rot);
        parentG = rot[par];
        pa = pos[par] + rot[par] * s.offsets[a];
    }
    quat rotA() const { return kJointParents[a] < 0 ? p.rot[a] : parentG * p.rot[a]; }
    vec3 posB(const quat& ga) const { return pa + ga * s.offsets[b]; }
    vec3 posC(const quat& ga) const { return posB(ga) + (ga * p.rot[b]) * s.offsets[c]; }
};

// Swing `a` so c lies on the ray a->target, then twist about that ray so the bend faces the
// pole. With a hinge, the twist aligns the hinge axis with pole x (a->target), which is defined
// even when the chain is straight (the midpoint method is not).
void aimChain(const Limb& L, Pose& p, const vec3& target, const vec3& pole, const vec3* hingeLocal = nullptr) {
    const int a = L.a;
    quat ga = L.rotA();
    const vec3 pa = L.pa;
    vec3 dirC = L.posC(ga) - pa, dirT = target - pa;
    const quat& parentG = L.parentG;
    if (glm::length(dirC) > 1e-6f && glm::length(dirT) > 1e-6f) {
        quat swing = rotationBetween(glm::normalize(dirC), glm::normalize(dirT));
        p.rot[a] = normalizeSafe(glm::inverse(parentG) * swing * ga);
    }
    ga = L.rotA();
    if (glm::length(dirT) < 1e-6f) return;
    vec3 axisT = glm::normalize(dirT);
    vec3 cur, want;
    if (hingeLocal) {
        cur = ga * *hingeLocal;
        want = glm::cross(pole, axisT);
    } else {
        cur = L.posB(ga) - pa;
        want = pole;
    }
    vec3 curPerp = cur - glm::dot(cur, axisT) * axisT;
    vec3 wantPerp = want - glm::dot(want, axisT) * axisT;
    if (glm::length(curPerp) > 1e-5f && glm::length(wantPerp) > 1e-6f) {
        curPerp = glm::normalize(curPerp);
        wantPerp = glm::normalize(wantPerp);
        float ang = std::atan2(glm::dot(glm::cross(curPerp, wantPerp), axisT), glm::dot(curPerp, wantPerp));
        p.rot[a] = normalizeSafe(glm::inverse(parentG) * glm::angleAxis(ang, axisT) * ga);
    }
}
}  // namespace

float solveTwoBoneIKHinge(const Skeleton& s, Pose& p, int a, int b, int c, const vec3& target, const vec3& pole,
                          const vec3& hingeAxisLocal, float minDeg, float maxDeg) {
    if (jointParent(b) != a || jointParent(c) != b || !isFinite(target) || !isFinite(pole)) return INFINITY;
    // In a's frame, c - a = ab + R(theta) bc (ab, bc: rest offsets). Splitting bc along the hinge
    // axis (fixed) and across it (rotating): |c - a|^2 = K + 2 (A cos theta + B sin theta).
    vec3 ax = glm::normalize(hingeAxisLocal);
    vec3 ab = s.offsets[b];
    vec3 bc = s.offsets[c];
    vec3 bcPar = glm::dot(bc, ax) * ax, bcPerp = bc - bcPar;
    vec3 abPerp = ab - glm::dot(ab, ax) * ax;
    float K = glm::dot(ab, ab) + glm::dot(bc, bc) + 2.0f * glm::dot(ab, bcPar);
    // R(theta) v = v cos + (ax x v) sin (v perpendicular to ax)
    float A = glm::dot(abPerp, bcPerp), B = glm::dot(abPerp, glm::cross(ax, bcPerp));
    float R = std::sqrt(A * A + B * B);
    const Limb limb(s, p, a, b, c);
    const vec3 pa = limb.pa;
    float d = glm::length(target - pa);
    float lo = deg2rad(minDeg), hi = deg2rad(maxDeg);
    float theta = lo;
    if (R > 1e-9f) {
        float phi = std::atan2(B, A);  // A cos + B sin = R cos(theta - phi)
        float want = glm::clamp((d * d - K) / (2.0f * R), -1.0f, 1.0f);
        float base = std::acos(want);
        // Candidates theta = phi +- base; pick the one inside the range (prefer the smaller bend).
        float best = INFINITY;
        float tried[6];
        int numTried = 0;
        for (float cand : {phi + base, phi - base, phi + base - 2 * kPi, phi - base + 2 * kPi, phi + base + 2 * kPi, phi - base - 2 * kPi}) {
            float cl = glm::clamp(cand, lo, hi);
            // Candidates clamped onto one already tried (a range end, mostly) have its error,
            // which cannot beat the best by 1e-6: skipping them spares their sin/cos.
            if (std::find(tried, tried + numTried, cl) != tried + numTried) continue;
            tried[numTried++] = cl;
            auto lenAt = [&](float t) {
                vec3 v = ab + bcPar + bcPerp * std::cos(t) + glm::cross(ax, bcPerp) * std::sin(t);
                return glm::length(v);
            };
            float err = std::fabs(lenAt(cl) - d);
            if (err < best - 1e-6f) {
                best = err;
                theta = cl;
            }
        }
    }
    p.rot[b] = glm::angleAxis(theta, ax);
    aimChain(limb, p, target, pole, &ax);
    return glm::length(limb.posC(limb.rotA()) - target);
}

}  // namespace mar
