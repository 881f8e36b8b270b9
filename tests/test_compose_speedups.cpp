// The cold-composition speed-ups change no output: the leg-only FK of the sole queries equals the
// full FK bit for bit, the rate limiter's incremental velocity update equals recomputing every
// velocity each pass, and the composer's profile counts the lanes it generated.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "core/motion/kinematics.h"
#include "core/rig/joint_rate.h"
#include "core/rig/leg_fk.h"
#include "core/timeline/compose_profile.h"
#include "core/timeline/composer.h"

using namespace mar;

namespace {

quat randomRotation(std::mt19937& rng, float maxRad) {
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    vec3 axis(u(rng), u(rng), u(rng));
    if (glm::length(axis) < 1e-3f) axis = vec3(0, 1, 0);
    return glm::angleAxis(maxRad * u(rng), glm::normalize(axis));
}

// limitJointRates as it was before the incremental update: every velocity recomputed each pass.
quat aligned(const quat& ref, const quat& q) { return glm::dot(ref, q) < 0.0f ? -q : q; }
vec3 delta(const quat& a, const quat& b) {
    quat d = glm::conjugate(a) * aligned(a, b);
    float s = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    if (s < 1e-9f) return vec3(0.0f);
    float ang = 2.0f * std::atan2(s, d.w);
    return vec3(d.x, d.y, d.z) * (ang / s);
}
void referenceLimit(Motion& m, const rig::RateLimits& lim) {
    const int n = m.numFrames();
    const float step = deg2rad(lim.stepDeg), acc = deg2rad(lim.accelDeg);
    std::vector<quat> q(n), next(n);
    std::vector<vec3> w(n);
    std::vector<uint8_t> mark(n);
    for (int j = 0; j < kNumJoints; ++j) {
        for (int f = 0; f < n; ++f) q[f] = f ? aligned(q[f - 1], m.frames[f].rot[j]) : m.frames[f].rot[j];
        bool touched = false;
        for (int pass = 0; pass < lim.maxPasses; ++pass) {
            for (int f = 1; f < n; ++f) w[f] = delta(q[f - 1], q[f]);
            std::fill(mark.begin(), mark.end(), 0);
            bool any = false;
            for (int f = 1; f + 1 < n; ++f) {
                bool fast = glm::length(w[f]) > step || glm::length(w[f + 1]) > step;
                bool jerk = glm::length(w[f + 1] - w[f]) > acc;
                if (fast || jerk) mark[f] = 1, any = true;
            }
            if (!any) break;
            touched = true;
            for (int f = 1; f + 1 < n; ++f) {
                if (!mark[f]) continue;
                quat a = q[f - 1], b = aligned(a, q[f]), c = aligned(a, q[f + 1]);
                next[f] = normalizeSafe(quat(a.w + 2 * b.w + c.w, a.x + 2 * b.x + c.x, a.y + 2 * b.y + c.y, a.z + 2 * b.z + c.z));
                next[f] = aligned(q[f], next[f]);
            }
            for (int f = 1; f + 1 < n; ++f)
                if (mark[f]) q[f] = next[f];
        }
        if (touched)
            for (int f = 0; f < n; ++f) m.frames[f].rot[j] = q[f];
    }
}

// solveTwoBoneIKHinge as it was before the limb's FK was shared: full FK before each step.
quat refBetween(const vec3& u, const vec3& v) {
    float d = glm::clamp(glm::dot(u, v), -1.0f, 1.0f);
    if (d > 0.999999f) return quat(1, 0, 0, 0);
    vec3 axis = glm::cross(u, v);
    if (glm::length(axis) < 1e-6f) {
        axis = glm::cross(u, vec3(1, 0, 0));
        if (glm::length(axis) < 1e-6f) axis = glm::cross(u, vec3(0, 1, 0));
    }
    return glm::angleAxis(std::acos(d), glm::normalize(axis));
}
float referenceHinge(const Skeleton& s, Pose& p, int a, int b, int c, const vec3& target, const vec3& pole,
                     const vec3& hingeAxisLocal, float minDeg, float maxDeg) {
    vec3 ax = glm::normalize(hingeAxisLocal);
    vec3 ab = s.offsets[b], bc = s.offsets[c];
    vec3 bcPar = glm::dot(bc, ax) * ax, bcPerp = bc - bcPar;
    vec3 abPerp = ab - glm::dot(ab, ax) * ax;
    float K = glm::dot(ab, ab) + glm::dot(bc, bc) + 2.0f * glm::dot(ab, bcPar);
    float A = glm::dot(abPerp, bcPerp), B = glm::dot(abPerp, glm::cross(ax, bcPerp));
    float R = std::sqrt(A * A + B * B);
    vec3 pa = jointPositions(s, p)[a];
    float d = glm::length(target - pa);
    float lo = deg2rad(minDeg), hi = deg2rad(maxDeg), theta = lo;
    if (R > 1e-9f) {
        float phi = std::atan2(B, A);
        float base = std::acos(glm::clamp((d * d - K) / (2.0f * R), -1.0f, 1.0f));
        float best = INFINITY;
        for (float cand : {phi + base, phi - base, phi + base - 2 * kPi, phi - base + 2 * kPi, phi + base + 2 * kPi, phi - base - 2 * kPi}) {
            float cl = glm::clamp(cand, lo, hi);
            vec3 v = ab + bcPar + bcPerp * std::cos(cl) + glm::cross(ax, bcPerp) * std::sin(cl);
            float err = std::fabs(glm::length(v) - d);
            if (err < best - 1e-6f) best = err, theta = cl;
        }
    }
    p.rot[b] = glm::angleAxis(theta, ax);
    auto pos = jointPositions(s, p);
    auto gr = globalRotations(p);
    vec3 dirC = pos[c] - pa, dirT = target - pa;
    quat parentG = gr[jointParent(a)];
    if (glm::length(dirC) > 1e-6f && glm::length(dirT) > 1e-6f)
        p.rot[a] = normalizeSafe(glm::inverse(parentG) * refBetween(glm::normalize(dirC), glm::normalize(dirT)) * gr[a]);
    gr = globalRotations(p);
    if (glm::length(dirT) >= 1e-6f) {
        vec3 axisT = glm::normalize(dirT);
        vec3 cur = gr[a] * ax, want = glm::cross(pole, axisT);
        vec3 curPerp = cur - glm::dot(cur, axisT) * axisT, wantPerp = want - glm::dot(want, axisT) * axisT;
        if (glm::length(curPerp) > 1e-5f && glm::length(wantPerp) > 1e-6f) {
            curPerp = glm::normalize(curPerp);
            wantPerp = glm::normalize(wantPerp);
            float ang = std::atan2(glm::dot(glm::cross(curPerp, wantPerp), axisT), glm::dot(curPerp, wantPerp));
            p.rot[a] = normalizeSafe(glm::inverse(parentG) * glm::angleAxis(ang, axisT) * gr[a]);
        }
    }
    return glm::length(jointPositions(s, p)[c] - target);
}

}  // namespace

TEST_CASE("leg-chain FK equals the full FK on the leg joints, bit for bit") {
    std::mt19937 rng(7);
    const Skeleton& s = defaultSkeleton();
    for (int trial = 0; trial < 200; ++trial) {
        Pose p;
        p.root = vec3(0.3f * trial, 0.9f, -0.1f * trial);
        for (auto& q : p.rot) q = randomRotation(rng, 1.5f);
        JointPositions pos{};
        std::array<quat, kNumJoints> rot{};
        rig::legChainFK(s, p, pos, rot);
        auto fullPos = jointPositions(s, p);
        auto fullRot = globalRotations(p);
        for (int j : {Pelvis, LeftHip, RightHip, LeftKnee, RightKnee, LeftAnkle, RightAnkle, LeftFoot, RightFoot}) {
            CHECK(std::memcmp(&pos[j], &fullPos[j], sizeof(vec3)) == 0);
            CHECK(std::memcmp(&rot[j], &fullRot[j], sizeof(quat)) == 0);
        }
    }
}

TEST_CASE("poseFK equals jointPositions and globalRotations, bit for bit") {
    std::mt19937 rng(5);
    const Skeleton& s = defaultSkeleton();
    for (int trial = 0; trial < 200; ++trial) {
        Pose p;
        p.root = vec3(0.2f * trial, 0.9f, 0.1f * trial);
        for (auto& q : p.rot) q = randomRotation(rng, 1.5f);
        JointPositions pos{};
        std::array<quat, kNumJoints> rot{};
        poseFK(s, p, pos, rot);
        auto fullPos = jointPositions(s, p);
        auto fullRot = globalRotations(p);
        CHECK(std::memcmp(&pos, &fullPos, sizeof(pos)) == 0);
        CHECK(std::memcmp(&rot, &fullRot, sizeof(rot)) == 0);
    }
}

TEST_CASE("hinge IK with the limb's FK shared gives the full-FK solve, bit for bit") {
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    const Skeleton& s = defaultSkeleton();
    int reached = 0;
    for (int trial = 0; trial < 400; ++trial) {
        Pose p;
        p.root = vec3(u(rng), 0.9f, u(rng));
        for (auto& q : p.rot) q = randomRotation(rng, 1.2f);
        const bool leg = trial % 2 == 0;
        const int a = leg ? (trial % 4 == 0 ? LeftHip : RightHip) : (trial % 4 == 1 ? LeftShoulder : RightShoulder);
        const int b = leg ? a + 3 : a + 2, c = leg ? b + 3 : b + 2;
        const vec3 start = jointPositions(s, p)[a];
        const vec3 target = start + vec3(u(rng), u(rng), u(rng)) * (leg ? 0.8f : 0.6f);
        vec3 pole(u(rng), u(rng), u(rng));
        if (glm::length(pole) < 1e-3f) pole = vec3(0, 0, 1);
        pole = glm::normalize(pole);
        const vec3 hinge = glm::normalize(vec3(1.0f, 0.1f * u(rng), 0.1f * u(rng)));
        Pose q = p;
        float got = solveTwoBoneIKHinge(s, p, a, b, c, target, pole, hinge, 0.0f, 145.0f);
        float want = referenceHinge(s, q, a, b, c, target, pole, hinge, 0.0f, 145.0f);
        CHECK(std::memcmp(&got, &want, sizeof(float)) == 0);
        CHECK(std::memcmp(p.rot.data(), q.rot.data(), sizeof(quat) * kNumJoints) == 0);
        reached += got < 1e-3f;
    }
    CHECK(reached > 60);   // the random targets exercise real solves, not only unreachable ones
}

TEST_CASE("rate limiter: updating only the velocities next to changed frames gives the full recomputation") {
    std::mt19937 rng(11);
    for (int trial = 0; trial < 6; ++trial) {
        Motion m;
        m.frames.resize(90);
        // Smooth swings with a few pops (jumps of up to ~60 degrees), so many passes run.
        for (int f = 0; f < m.numFrames(); ++f)
            for (int j = 0; j < kNumJoints; ++j)
                m.frames[f].rot[j] = glm::angleAxis(0.02f * f * (1 + j % 3), vec3(0, 1, 0));
        std::uniform_int_distribution<int> fr(1, 88), jt(0, kNumJoints - 1);
        for (int k = 0; k < 12; ++k) m.frames[fr(rng)].rot[jt(rng)] = randomRotation(rng, 1.0f + 0.2f * trial);
        Motion ref = m;
        rig::RateLimits lim;
        lim.maxPasses = 50 + 100 * trial;
        rig::limitJointRates(m, lim);
        referenceLimit(ref, lim);
        bool same = true;
        for (int f = 0; f < m.numFrames(); ++f) same = same && std::memcmp(&m.frames[f], &ref.frames[f], sizeof(Pose)) == 0;
        CHECK(same);
    }
}

TEST_CASE("compose profile: a fresh composition generates every lane, an edit only the edited one") {
    timeline::Document d;
    timeline::LaneId a = timeline::addLane(d, "body").id;
    timeline::LaneId b = timeline::addLane(d, "upper").id;
    timeline::addClip(d, a, 0.0, 2.0, "walk forward");
    timeline::ClipId wave = timeline::addClip(d, b, 0.5, 1.5, "wave with the right hand").id;
    timeline::Composer c;
    (void)c.compose(d);
    timeline::ComposeProfile p = timeline::lastComposeProfile();
    CHECK(p.lanesGenerated == 2);
    CHECK(p.generateCpuMs >= 0.0);
    CHECK(p.composeWallMs >= 0.0);
    d.clip(wave)->seed = 5;
    (void)c.compose(d);
    CHECK(timeline::lastComposeProfile().lanesGenerated == 1);
}
