// TEACH (in time) and SINC (in space) composition rules, as DESIGN §4.3-4.4 state them.
#include <doctest/doctest.h>

#include "core/compose/plan_motion.h"
#include "core/compose/teach.h"
#include "core/models/builtin.h"
#include "core/motion/kinematics.h"
#include "core/rig/rig.h"
#include "core/text/prompt_parser.h"
#include "synth_checks.h"

using namespace mar;
using namespace mar::compose;
using namespace mar::test;

namespace {
// A motion whose every joint rotation is a distinct constant, so ownership is visible.
Motion tagged(float angle, int frames, vec3 root = vec3(0, 0.95f, 0)) {
    Motion m;
    Pose p = Pose::rest();
    p.root = root;
    for (int j = 0; j < kNumJoints; ++j) p.rot[j] = axisAngle(vec3(0, 1, 0), angle);
    m.frames.assign(frames, p);
    return m;
}
float tagOf(const Pose& p, int j) { return 2.0f * std::atan2(p.rot[j].y, p.rot[j].w); }
}  // namespace

TEST_CASE("invalid compositions are handled") {
    StitchResult r = stitchAll({});
    CHECK(r.motion.frames.empty());
    ActionPlan empty;
    CHECK_FALSE(motionFromPlan(empty));
    ActionPlan unknown;
    unknown.steps = {{spec("no_such_action")}};
    CHECK_FALSE(motionFromPlan(unknown));
    ActionPlan p;
    p.steps = {{spec("walk")}};
    PlanOptions o;
    o.totalDuration = -3.0f;
    CHECK_FALSE(motionFromPlan(p, o));
    Motion seq;
    appendTeach(seq, Motion{});
    CHECK(seq.frames.empty());
}

TEST_CASE("SINC pair: B (fewer parts) overwrites its parts, A supplies the rest, trimmed to the shorter") {
    Motion walk = tagged(0.1f, 40), wave = tagged(0.2f, 30);
    PartSet walkParts = kLegsAndRoot | partBit(Part::Spine) | partBit(Part::LeftArm) | partBit(Part::RightArm);
    StitchResult r = stitchPair({&walk, walkParts, "walk"}, {&wave, partBit(Part::RightArm), "wave"});
    REQUIRE(r.motion.numFrames() == 30);
    CHECK(tagOf(r.motion.frames[5], RightShoulder) == doctest::Approx(0.2f));
    CHECK(tagOf(r.motion.frames[5], LeftShoulder) == doctest::Approx(0.1f));
    CHECK(tagOf(r.motion.frames[5], LeftHip) == doctest::Approx(0.1f));
    CHECK(tagOf(r.motion.frames[5], Head) == doctest::Approx(0.1f));  // nobody asked: A supplies it
    // The walk lost its right arm: reported.
    REQUIRE(r.conflicts.size() == 1);
    CHECK(r.conflicts[0].loser == "walk");
    CHECK(r.conflicts[0].parts == partBit(Part::RightArm));
}

TEST_CASE("SINC pair: when B involves a leg or the root, B supplies both legs, root rotation and translation") {
    Motion wave = tagged(0.3f, 20, vec3(5, 1, 5)), kick = tagged(0.4f, 20, vec3(-1, 0.9f, 2));
    PartSet waveParts = partBit(Part::RightArm) | partBit(Part::LeftArm) | partBit(Part::Spine) | partBit(Part::Head);
    PartSet kickParts = partBit(Part::RightLeg);
    StitchResult r = stitchPair({&wave, waveParts, "arms"}, {&kick, kickParts, "kick"});
    const Pose& p = r.motion.frames[0];
    CHECK(tagOf(p, LeftHip) == doctest::Approx(0.4f));   // both legs from B
    CHECK(tagOf(p, RightKnee) == doctest::Approx(0.4f));
    CHECK(tagOf(p, Pelvis) == doctest::Approx(0.4f));    // root rotation from B
    CHECK(p.root.x == doctest::Approx(-1.0f));           // translation from B
    CHECK(tagOf(p, RightShoulder) == doctest::Approx(0.3f));
}

TEST_CASE("SINC many: the base is the one with legs/root; fewer parts wins a conflict") {
    Motion a = tagged(0.1f, 10), b = tagged(0.2f, 10), c = tagged(0.3f, 10);
    PartSet walk = kLegsAndRoot | partBit(Part::LeftArm) | partBit(Part::RightArm) | partBit(Part::Spine);
    PartSet twoArms = partBit(Part::LeftArm) | partBit(Part::RightArm) | partBit(Part::Head);  // e.g. clap + look
    PartSet oneArm = partBit(Part::RightArm);                                                 // wave
    StitchResult r = stitchAll({{&b, twoArms, "clap"}, {&a, walk, "walk"}, {&c, oneArm, "wave"}});
    const Pose& p = r.motion.frames[0];
    CHECK(tagOf(p, LeftHip) == doctest::Approx(0.1f));        // walk is the base (legs)
    CHECK(tagOf(p, LeftShoulder) == doctest::Approx(0.2f));   // clap takes the left arm from the walk
    CHECK(tagOf(p, RightShoulder) == doctest::Approx(0.3f));  // wave (1 part) beats clap (3) for the right arm
    CHECK(tagOf(p, Head) == doctest::Approx(0.2f));
    bool clapLost = false;
    for (const auto& cf : r.conflicts) clapLost |= cf.loser == "clap" && cf.winner == "wave" && cf.parts == partBit(Part::RightArm);
    CHECK(clapLost);
    // Ownership without motions: without any legs, the most parts is the base.
    auto owner = assignParts({oneArm, twoArms});
    CHECK(owner[static_cast<int>(Part::LeftLeg)] == 1);
    CHECK(owner[static_cast<int>(Part::RightArm)] == 0);
}

TEST_CASE("TEACH alignment rotates by the heading difference and translates to the last position") {
    Motion prev = tagged(0.0f, 5, vec3(2, 0.95f, 3));
    prev.frames.back().rot[0] = yawRotation(deg2rad(90));
    Motion next = tagged(0.0f, 10, vec3(0, 0.9f, 0));
    for (int f = 0; f < 10; ++f) next.frames[f].root.z = 0.1f * f;  // walks along +Z
    Motion al = alignTo(prev.frames.back(), next);
    CHECK(al.frames[0].root.x == doctest::Approx(2.0f));
    CHECK(al.frames[0].root.z == doctest::Approx(3.0f));
    CHECK(al.frames[0].root.y == doctest::Approx(0.9f));  // height kept
    CHECK(al.frames[9].root.x == doctest::Approx(2.9f));  // +Z turned by +90 degrees is +X
    CHECK(headingOf(al.frames[0].rot[0]) == doctest::Approx(deg2rad(90)));
}

TEST_CASE("TEACH Slerp transition: 8 frames, end points excluded, length unchanged, small transition distance") {
    Motion walk = synthOrDie(spec("walk"));
    Motion wave = synthOrDie(spec("wave"), 2);  // independently generated: starts far from the walk's end
    Motion seq = walk;
    AppendReport rep = appendTeach(seq, wave);
    CHECK(seq.numFrames() == walk.numFrames() + wave.numFrames());
    CHECK(rep.distanceAfter < rep.distanceBefore + 1e-6f);
    CHECK(rep.distanceAfter < 0.02f);  // issue 4 target: < 2 cm after blending
    // Frames after the transition are the (aligned) wave's own.
    Motion al = alignTo(walk.frames.back(), wave);
    CHECK(transitionDistance(seq.skeleton, seq.frames[rep.boundaryFrame + 8], al.frames[8]) < 1e-5f);
    // Weights strictly inside (0,1): the first transition frame is not the previous last pose.
    CHECK(transitionDistance(seq.skeleton, seq.frames[rep.boundaryFrame], walk.frames.back()) > 0.0f);
}

TEST_CASE("a two-step plan continues from where the first action ends") {
    ActionPlan plan;
    ActionSpec w = spec("walk");
    w.params.count = 3;
    plan.steps = {{w}, {spec("turn")}};
    auto pm = motionFromPlan(plan);
    REQUIRE(pm);
    REQUIRE(pm->steps.size() == 2);
    const auto& s1 = pm->steps[1];
    CHECK(s1.transitionAfter < 0.02f);
    // The turn happens where the walk stopped (about 2 m ahead), not back at the origin.
    CHECK(pm->motion.frames.back().root.z > 1.4f);
    Plausibility p = checkPlausibility(pm->motion);
    CHECK(p.footSlide < kMaxFootSlide);
    CHECK(p.penetration < kMaxPenetration);
}

TEST_CASE("a simultaneous step stitches a wave onto a walk") {
    ActionPlan plan;
    plan.steps = {{spec("walk"), spec("wave")}};
    auto pm = motionFromPlan(plan);
    REQUIRE(pm);
    const Motion& m = pm->motion;
    auto pos = motionJointPositions(m);
    int above = 0;
    for (const auto& j : pos) above += j[RightWrist].y > j[RightShoulder].y;
    CHECK(above > static_cast<int>(pos.size()) / 2);           // the wave's arm
    CHECK(m.frames.back().root.z - m.frames.front().root.z > 1.0f);  // the walk's legs
    CHECK_FALSE(pm->conflicts.empty());                          // the walk's right arm swing was overridden
}

namespace {
float horizontalSpeed(const Motion& m, int f) {
    int a = std::max(0, f - 1), b = std::min(m.numFrames() - 1, f + 1);
    vec3 d = m.frames[b].root - m.frames[a].root;
    return std::hypot(d.x, d.z) * m.fps / static_cast<float>(std::max(1, b - a));
}
// Mean joint distance to the neutral stance, both taken relative to the pelvis (position and heading).
float fromNeutral(const Pose& p) {
    Pose a = p, n = rig::neutralStance(defaultSkeleton());
    a.rot[0] = removeYaw(a.rot[0]);
    a.root = n.root;
    auto ja = jointPositions(defaultSkeleton(), a), jn = jointPositions(defaultSkeleton(), n);
    float s = 0;
    for (int j = 0; j < kNumJoints; ++j) s += glm::length(ja[j] - jn[j]);
    return s / kNumJoints;
}
}  // namespace

TEST_CASE("across steps: a walk decelerates into a sit, a run takes off into a jump (both models)") {
    auto set = models::builtinModels();
    for (const char* name : {"procedural", "auto"}) {  // auto: walks and runs from the database when it has them
        const model::MotionModel* mdl = set.find(name);
        if (!mdl) {
            MESSAGE("no " << name << " model: " << models::libraryNote());
            continue;
        }
        CAPTURE(name);
        PlanOptions o;
        o.model = mdl;
        ActionPlan sit;
        sit.steps = {{spec("walk")}, {spec("sit")}};
        auto pm = motionFromPlan(sit, o);
        REQUIRE(pm);
        const Motion& m = pm->motion;
        const int b = pm->steps[1].firstFrame, k = static_cast<int>(std::lround(0.3f * m.fps));
        REQUIRE(b > k);
        // Still moving into the sit: no stop between the steps, and slowing down as it begins
        // (along the walk; the sit then moves the pelvis back over the seat on its own).
        vec3 dir = m.frames[b - 1].root - m.frames[b - 3].root;
        dir.y = 0;
        REQUIRE(glm::length(dir) > 1e-3f);
        dir = glm::normalize(dir);
        auto forward = [&](int f) { return glm::dot(m.frames[f + 1].root - m.frames[f - 1].root, dir) * 0.5f * m.fps; };
        for (int f = b - k; f <= b + 1; ++f) {
            CAPTURE(f);
            CHECK(forward(f) > 0.05f);
        }
        CHECK(forward(b + 2) < 0.5f * forward(b - k));
        // Never back at the neutral standing pose around the boundary.
        float least = 1e9f;
        for (int f = b - k; f <= b + k; ++f) least = std::min(least, fromNeutral(m.frames[f]));
        CHECK(least > 0.01f);
        Plausibility p = checkPlausibility(m);
        CHECK(p.penetration < kMaxPenetration);

        // A jump after a run carries the run's speed; a jump alone stays in place.
        ActionPlan runJump;
        runJump.steps = {{spec("run")}, {spec("jump")}};
        auto rj = motionFromPlan(runJump, o);
        REQUIRE(rj);
        const Motion& r = rj->motion;
        const int jb = rj->steps[1].firstFrame;
        CHECK(horizontalSpeed(r, jb) > 0.8f);
        vec3 rd = r.frames[jb - 1].root - r.frames[jb - 3].root;
        rd.y = 0;
        REQUIRE(glm::length(rd) > 1e-3f);
        CHECK(glm::dot(r.frames.back().root - r.frames[jb].root, glm::normalize(rd)) > 0.5f);  // carried forward
    }
}

TEST_CASE("\"leap forward twice\" leaps twice with the procedural model (two flights, seeds 1-3)") {
    const model::MotionModel* proc = models::defaultModels().find("procedural");
    REQUIRE(proc);
    ActionPlan plan = parsePrompt("leap forward twice");
    REQUIRE(plan.steps.size() == 1);
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        CAPTURE(seed);
        PlanOptions o;
        o.seed = seed;
        o.model = proc;
        auto r = motionFromPlan(plan, o);
        REQUIRE(r);
        auto J = motionJointPositions(r->motion);
        const float ankleRest = r->motion.skeleton.restPositions()[LeftAnkle].y;
        int flights = 0, run = 0;
        for (const auto& j : J) {
            bool air = std::min(j[LeftAnkle].y, j[RightAnkle].y) - ankleRest > 0.04f;
            if (air && run++ == 0) ++flights;
            if (!air) run = 0;
        }
        CHECK(flights == 2);  // was 1 on seeds 2-3: the second leap did not fit the time
    }
}

// "walk down the stairs then walk forward": the boundary's foot lock keeps the feet on the lower
// floor. It pinned them to y = 0, pulling them 0.5 m up in one frame into a squat for ~25 frames.
TEST_CASE("stairs down then a walk: the feet stay on the lower floor across the boundary (both models)") {
    auto set = models::builtinModels();
    for (const char* name : {"procedural", "auto"}) {
        const model::MotionModel* mdl = set.find(name);
        if (!mdl) {
            MESSAGE("no " << name << " model: " << models::libraryNote());
            continue;
        }
        CAPTURE(name);
        ActionSpec down = spec("climb_stairs");
        down.params.direction = Direction::Down;
        ActionPlan plan;
        plan.steps = {{down}, {spec("walk")}};
        for (uint32_t seed : {1u, 2u, 3u}) {
            CAPTURE(seed);
            PlanOptions o;
            o.model = mdl;
            o.seed = seed;
            auto pm = motionFromPlan(plan, o);
            REQUIRE(pm);
            const Motion& m = pm->motion;
            const int b = pm->steps[1].firstFrame;
            const float floorY = rig::lowestSole(m.skeleton, m.frames[b - 1]);
            REQUIRE(floorY < -0.4f);
            float worstJump = 0.0f, highest = -1e9f;
            for (int f = b - 15; f < std::min(m.numFrames(), b + 40); ++f) {
                const float l = rig::lowestSole(m.skeleton, m.frames[f]);
                worstJump = std::max(worstJump, std::fabs(l - rig::lowestSole(m.skeleton, m.frames[f - 1])));
                highest = std::max(highest, l);
            }
            CHECK(worstJump < 0.1f);          // no foot pulled up in one frame
            CHECK(highest < floorY + 0.15f);  // one foot always near the lower floor: no squat over it
        }
    }
}
