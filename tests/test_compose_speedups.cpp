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
