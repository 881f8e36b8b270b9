// The SMPL skeleton table and the seven body parts (DESIGN §4.1-4.2).
#include <doctest/doctest.h>

#include "core/motion/motion.h"

using namespace mar;

TEST_CASE("bad names and indices are rejected") {
    CHECK_FALSE(jointFromName("tail"));
    CHECK_FALSE(partFromName("tentacle"));
    CHECK(std::string(jointName(99)) == "?");
    CHECK(jointParent(-3) == -1);
    CHECK(mirrorJoint(77) == 77);
}

TEST_CASE("joints: SMPL names and parents, parents precede children") {
    CHECK(std::string(jointName(0)) == "pelvis");
    CHECK(std::string(jointName(15)) == "head");
    CHECK(std::string(jointName(23)) == "right_hand");
    CHECK(jointParent(16) == 13);
    CHECK(jointParent(8) == 5);
    for (int j = 1; j < kNumJoints; ++j) CHECK(jointParent(j) < j);
    for (int j = 0; j < kNumJoints; ++j) CHECK(jointFromName(jointName(j)).value() == j);
}

TEST_CASE("mirroring swaps sides, is an involution and keeps the tree") {
    for (int j = 0; j < kNumJoints; ++j) {
        int m = mirrorJoint(j);
        CHECK(mirrorJoint(m) == j);
        std::string a = jointName(j), b = jointName(m);
        if (a.rfind("left_", 0) == 0) CHECK(b == "right_" + a.substr(5));
        else if (a.rfind("right_", 0) == 0) CHECK(b == "left_" + a.substr(6));
        else CHECK(m == j);
        if (j > 0) CHECK(jointParent(m) == mirrorJoint(jointParent(j)));
    }
    // The default skeleton is mirror-symmetric across x = 0.
    auto rest = defaultSkeleton().restPositions();
    for (int j = 0; j < kNumJoints; ++j) {
        vec3 a = rest[j], b = rest[mirrorJoint(j)];
        CHECK(a.x == doctest::Approx(-b.x));
        CHECK(a.y == doctest::Approx(b.y));
    }
}

TEST_CASE("kJointHasChildren marks exactly the joints that are some joint's parent") {
    for (int j = 0; j < kNumJoints; ++j) {
        bool parent = false;
        for (int k = 0; k < kNumJoints; ++k) parent = parent || kJointParents[k] == j;
        CHECK(kJointHasChildren[j] == parent);
    }
    CHECK(partOfJoint(-1) == Part::Root);
    CHECK(partOfJoint(kNumJoints) == Part::Root);
}

TEST_CASE("the seven parts partition the 24 joints; names and aliases") {
    int count[kNumJoints] = {};
    for (int p = 0; p < kNumParts; ++p)
        for (int j : partJoints(static_cast<Part>(p))) {
            ++count[j];
            CHECK(partOfJoint(j) == static_cast<Part>(p));
        }
    for (int j = 0; j < kNumJoints; ++j) CHECK(count[j] == 1);
    CHECK(partFromName("left arm").value() == Part::LeftArm);
    CHECK(partFromName("Right_Leg").value() == Part::RightLeg);
    CHECK(partSetToString(partBit(Part::Head) | partBit(Part::Root)) == "root+head");
    CHECK(partSetToString(0) == "none");
    CHECK(mirrorPart(Part::LeftArm) == Part::RightArm);
    CHECK(partCount(kAllParts) == 7);
}

TEST_CASE("motion validation and resampling by time") {
    Motion m;
    CHECK_FALSE(m.validate());  // zero-length motion
    m.frames.assign(31, Pose::rest());
    for (int f = 0; f <= 30; ++f) m.frames[f].root.z = f / 30.0f;  // 1 m/s for 1 s
    CHECK(m.validate());
    m.fps = 0;
    CHECK_FALSE(m.validate());
    m.fps = 30;
    m.frames[3].rot[5] = quat(2, 0, 0, 0);
    CHECK_FALSE(m.validate());  // non-unit rotation
    m.frames[3].rot[5] = quat(1, 0, 0, 0);
    m.frames[4].root.x = NAN;
    CHECK_FALSE(m.validate());
    m.frames[4].root.x = 0;
    auto r = resample(m, 120.0f);
    REQUIRE(r);
    CHECK(r->numFrames() == 121);
    CHECK(r->duration() == doctest::Approx(1.0f));
    CHECK(r->frames[60].root.z == doctest::Approx(0.5f));
    CHECK(r->sample(0.25f).root.z == doctest::Approx(0.25f));
    CHECK_FALSE(resample(m, -1.0f));
    CHECK_FALSE(resample(m, NAN));
}
