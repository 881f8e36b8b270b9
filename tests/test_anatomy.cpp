// The anatomical axis table: each entry checked by what it does to the body (forward kinematics),
// for both sides; decomposition inverts composition; limits catch impossible joints.
#include <doctest/doctest.h>

#include "core/motion/kinematics.h"
#include "core/rig/anatomy.h"

using namespace mar;
using anat::Dof;

namespace {
JointPositions posed(int joint, Dof d, float deg) {
    Pose p = Pose::rest();
    p.rot[joint] = anat::rot(joint, d, deg);
    return jointPositions(defaultSkeleton(), p);
}
}  // namespace

TEST_CASE("invalid or degenerate input to the table is harmless") {
    CHECK(anat::limitViolation(Pelvis, quat(1, 0, 0, 0)).empty());
    CHECK(anat::limitViolation(LeftKnee, quat(0, 0, 0, 0)).empty());  // zero quaternion = identity
    anat::Angles a = anat::decompose(LeftKnee, quat(NAN, 0, 0, 0));
    CHECK(a.flex == doctest::Approx(0.0f));
}

TEST_CASE("shoulder flexion puts the wrist in front of the shoulder, on both sides") {
    for (int sh : {LeftShoulder, RightShoulder}) {
        int wr = sh == LeftShoulder ? LeftWrist : RightWrist;
        auto j = posed(sh, Dof::Flexion, 90);
        CHECK(j[wr].z > j[sh].z + 0.4f);
        CHECK(std::fabs(j[wr].x - j[sh].x) < 0.05f);
        auto up = posed(sh, Dof::Abduction, 90);  // elevation from the T-pose: arm overhead
        CHECK(up[wr].y > up[sh].y + 0.4f);
        auto down = posed(sh, Dof::Abduction, -90);
        CHECK(down[wr].y < down[sh].y - 0.4f);
    }
}

TEST_CASE("hip flexion moves the knee forward; knee flexion moves the ankle back; abduction moves the leg out") {
    for (int hip : {LeftHip, RightHip}) {
        int knee = hip + 3, ankle = hip + 6;
        auto f = posed(hip, Dof::Flexion, 90);
        CHECK(f[knee].z > f[hip].z + 0.3f);
        auto k = posed(knee, Dof::Flexion, 90);
        CHECK(k[ankle].z < k[knee].z - 0.3f);
        auto a = posed(hip, Dof::Abduction, 30);
        float outward = hip == LeftHip ? 1.0f : -1.0f;
        CHECK((a[ankle].x - a[hip].x) * outward > 0.15f);
        auto d = posed(ankle, Dof::Flexion, 20);  // dorsiflexion: toes up
        int foot = ankle + 3;
        CHECK(d[foot].y > posed(ankle, Dof::Flexion, 0)[foot].y + 0.01f);
    }
}

TEST_CASE("spine flexion bends forward, rotation turns left, lateral bend goes left") {
    auto f = posed(Spine1, Dof::Flexion, 40);
    CHECK(f[Head].z > 0.2f);
    auto r = posed(Spine1, Dof::Rotation, 45);
    CHECK(r[LeftShoulder].z < r[RightShoulder].z);   // left shoulder swings back when turning left
    auto l = posed(Spine1, Dof::LateralBend, 30);
    CHECK(l[Head].x > 0.1f);
}

TEST_CASE("elbow flexion swings the forearm forward on both sides") {
    for (int el : {LeftElbow, RightElbow}) {
        int wr = el + 2;
        auto j = posed(el, Dof::Flexion, 90);
        CHECK(j[wr].z > j[el].z + 0.2f);
    }
}

TEST_CASE("decompose inverts joint3 and limits catch impossible knees") {
    for (int j = 1; j < kNumJoints; ++j) {
        quat q = anat::joint3(j, 30, -20, 15);
        anat::Angles a = anat::decompose(j, q);
        CHECK(a.flex == doctest::Approx(30).epsilon(0.01));
        CHECK(a.abd == doctest::Approx(-20).epsilon(0.01));
        CHECK(a.rot == doctest::Approx(15).epsilon(0.01));
    }
    CHECK(anat::limitViolation(LeftKnee, anat::rot(LeftKnee, Dof::Flexion, 90)).empty());
    CHECK_FALSE(anat::limitViolation(LeftKnee, anat::rot(LeftKnee, Dof::Flexion, -40)).empty());  // hyperextension
    CHECK_FALSE(anat::limitViolation(RightElbow, anat::rot(RightElbow, Dof::Flexion, 175)).empty());
    CHECK_FALSE(anat::limitViolation(Head, anat::rot(Head, Dof::Rotation, 120)).empty());
}
