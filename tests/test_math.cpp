// Quaternion, 6D, slerp and heading properties; FK and two-bone IK properties.
#include <doctest/doctest.h>

#include <random>

#include "core/math/rotation.h"
#include "core/motion/kinematics.h"

using namespace mar;

namespace {
quat randomQuat(std::mt19937& rng) {
    std::normal_distribution<float> n(0.0f, 1.0f);
    return normalizeSafe(quat(n(rng), n(rng), n(rng), n(rng)));
}
float rotDistance(const quat& a, const quat& b) { return 1.0f - std::fabs(glm::dot(a, b)); }
}  // namespace

TEST_CASE("invalid rotations are made safe") {
    CHECK(normalizeSafe(quat(0, 0, 0, 0)) == quat(1, 0, 0, 0));
    CHECK(normalizeSafe(quat(NAN, 0, 0, 0)) == quat(1, 0, 0, 0));
    CHECK(normalizeSafe(quat(INFINITY, 1, 0, 0)) == quat(1, 0, 0, 0));
    CHECK(fromRot6D({0, 0, 0, 0, 0, 0}) == quat(1, 0, 0, 0));
    CHECK(fromRot6D({1, 0, 0, 2, 0, 0}) == quat(1, 0, 0, 0));  // parallel rows
    CHECK(fromRot6D({NAN, 0, 0, 0, 1, 0}) == quat(1, 0, 0, 0));
    CHECK(axisAngle(vec3(0), 1.0f) == quat(1, 0, 0, 0));
    quat n = normalizeSafe(quat(2, 0, 0, 0));
    CHECK(n.w == doctest::Approx(1.0f));
}

TEST_CASE("6D rotation round trip and row convention") {
    std::mt19937 rng(1);
    for (int i = 0; i < 200; ++i) {
        quat q = randomQuat(rng);
        CHECK(rotDistance(fromRot6D(toRot6D(q)), q) < 1e-6f);
    }
    // 90 degrees about Z maps x -> y; row 0 of R is (0, -1, 0).
    Rot6D r = toRot6D(axisAngle(vec3(0, 0, 1), kPi / 2));
    CHECK(r[0] == doctest::Approx(0.0f).epsilon(1e-6));
    CHECK(r[1] == doctest::Approx(-1.0f));
    CHECK(r[3] == doctest::Approx(1.0f));
    // Gram-Schmidt repairs a skewed, unnormalised input into a proper rotation.
    quat q = fromRot6D({2, 0, 0, 0.5f, 3, 0});
    CHECK(rotDistance(q, quat(1, 0, 0, 0)) < 1e-6f);
}

TEST_CASE("rotation vectors round trip") {
    std::mt19937 rng(2);
    for (int i = 0; i < 200; ++i) {
        quat q = randomQuat(rng);
        CHECK(rotDistance(fromRotationVector(toRotationVector(q)), q) < 1e-6f);
    }
    vec3 rv = toRotationVector(axisAngle(vec3(0, 1, 0), 1.0f));
    CHECK(rv.y == doctest::Approx(1.0f));
}

TEST_CASE("slerp takes the short way and keeps sign continuity") {
    quat a = axisAngle(vec3(0, 1, 0), 0.1f);
    quat b = -axisAngle(vec3(0, 1, 0), 0.3f);  // same rotation as +, opposite sign
    quat m = slerpShortest(a, b, 0.5f);
    CHECK(rotDistance(m, axisAngle(vec3(0, 1, 0), 0.2f)) < 1e-6f);
    CHECK(glm::dot(m, a) > 0);
    std::vector<quat> seq{a, -a, a, -axisAngle(vec3(0, 1, 0), 0.2f)};
    makeSignContinuous(seq);
    for (size_t i = 1; i < seq.size(); ++i) CHECK(glm::dot(seq[i], seq[i - 1]) >= 0);
    CHECK(slerpShortest(a, b, 0.0f) == a);
}

TEST_CASE("heading sign convention: positive yaw turns from +Z towards +X (the character's left)") {
    CHECK(headingOf(quat(1, 0, 0, 0)) == doctest::Approx(0.0f));
    CHECK(headingOf(yawRotation(deg2rad(90))) == doctest::Approx(deg2rad(90)));
    vec3 f = yawRotation(deg2rad(90)) * vec3(0, 0, 1);
    CHECK(f.x == doctest::Approx(1.0f));
    quat tilted = yawRotation(0.7f) * axisAngle(vec3(1, 0, 0), 0.3f);
    CHECK(headingOf(tilted) == doctest::Approx(0.7f).epsilon(1e-4));
    CHECK(headingOf(removeYaw(tilted)) == doctest::Approx(0.0f).epsilon(1e-4));
}

TEST_CASE("forward kinematics of the rest pose reproduces the skeleton") {
    const Skeleton& s = defaultSkeleton();
    auto pos = jointPositions(s, Pose::rest(s));
    auto rest = s.restPositions();
    for (int j = 0; j < kNumJoints; ++j) CHECK(glm::length(pos[j] - rest[j]) < 1e-6f);
    auto g = forwardKinematics(s, Pose::rest(s));
    for (int j = 0; j < kNumJoints; ++j) CHECK(glm::length(vec3(g[j][3]) - rest[j]) < 1e-6f);
    // Skinning matrices of the rest pose are identity.
    auto sk = skinningMatrices(s, Pose::rest(s));
    for (int j = 0; j < kNumJoints; ++j)
        for (int c = 0; c < 4; ++c) CHECK(glm::length(sk[j][c] - mat4(1.0f)[c]) < 1e-6f);
    // Proportions: about 1.75 m tall with the head joint ~0.2 m below the crown; left is +X.
    CHECK(rest[Head].y == doctest::Approx(1.55f).epsilon(0.03));
    CHECK(rest[LeftHip].x > 0);
    CHECK(rest[LeftFoot].z > rest[LeftAnkle].z);  // toes point forward (+Z)
}

TEST_CASE("FK: bone lengths are preserved under any pose and matrices agree with positions") {
    const Skeleton& s = defaultSkeleton();
    std::mt19937 rng(3);
    for (int it = 0; it < 50; ++it) {
        Pose p = Pose::rest(s);
        for (auto& q : p.rot) q = randomQuat(rng);
        p.root = vec3(0.3f, 0.9f, -1.0f);
        auto pos = jointPositions(s, p);
        auto g = forwardKinematics(s, p);
        for (int j = 1; j < kNumJoints; ++j) {
            CHECK(glm::length(pos[j] - pos[jointParent(j)]) == doctest::Approx(glm::length(s.offsets[j])).epsilon(1e-4));
            CHECK(glm::length(vec3(g[j][3]) - pos[j]) < 1e-5f);
        }
    }
}

TEST_CASE("FK: left knee flexion about +X moves the left ankle backwards") {
    const Skeleton& s = defaultSkeleton();
    Pose p = Pose::rest(s);
    p.rot[LeftKnee] = axisAngle(vec3(1, 0, 0), deg2rad(90));
    auto pos = jointPositions(s, p);
    CHECK(pos[LeftAnkle].z < pos[LeftKnee].z - 0.3f);
    CHECK(pos[LeftAnkle].y == doctest::Approx(pos[LeftKnee].y).epsilon(0.1));
}

TEST_CASE("two-bone IK reaches reachable targets, bends towards the pole, clamps unreachable ones") {
    const Skeleton& s = defaultSkeleton();
    Pose p = Pose::rest(s);
    vec3 target(0.15f, 0.35f, 0.25f);
    float err = solveTwoBoneIK(s, p, LeftHip, LeftKnee, LeftAnkle, target, vec3(0, 0, 1));
    CHECK(err < 1e-3f);
    auto pos = jointPositions(s, p);
    CHECK(glm::length(pos[LeftAnkle] - target) < 1e-3f);
    CHECK(pos[LeftKnee].z > pos[LeftHip].z);  // knee bent forward, towards the pole
    // Bone lengths unchanged.
    CHECK(glm::length(pos[LeftKnee] - pos[LeftHip]) == doctest::Approx(glm::length(s.offsets[LeftKnee])).epsilon(1e-4));
    // Unreachable: the chain straightens towards the target, error = distance beyond reach.
    Pose q = Pose::rest(s);
    vec3 far(0.1f, -2.0f, 0.0f);
    float e2 = solveTwoBoneIK(s, q, LeftHip, LeftKnee, LeftAnkle, far, vec3(0, 0, 1));
    CHECK(e2 > 1.0f);
    auto qp = jointPositions(s, q);
    vec3 dirChain = glm::normalize(qp[LeftAnkle] - qp[LeftHip]);
    vec3 dirTarget = glm::normalize(far - qp[LeftHip]);
    CHECK(glm::dot(dirChain, dirTarget) > 0.999f);
    // Wrong chain: rejected without touching the pose.
    Pose r = Pose::rest(s);
    CHECK(std::isinf(solveTwoBoneIK(s, r, LeftHip, RightKnee, RightAnkle, target, vec3(0, 0, 1))));
    CHECK(r.rot[LeftHip] == quat(1, 0, 0, 0));
    // Arm IK with a backward pole keeps the elbow behind.
    Pose a = Pose::rest(s);
    vec3 hand(0.35f, 1.2f, 0.35f);
    CHECK(solveTwoBoneIK(s, a, LeftShoulder, LeftElbow, LeftWrist, hand, vec3(0, -1, -1)) < 1e-3f);
}
