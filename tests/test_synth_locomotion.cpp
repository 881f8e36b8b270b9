// Locomotion and dynamic actions: what a user would notice (distance, direction, heading,
// flight) and plausibility over every action and several seeds.
#include <doctest/doctest.h>

#include "core/rig/foot_contact.h"
#include "core/rig/rig.h"
#include "synth_checks.h"

using namespace mar;
using namespace mar::test;

namespace {
vec3 rootDelta(const Motion& m) { return m.frames.back().root - m.frames.front().root; }
float headingChangeDeg(const Motion& m) {
    float d = headingOf(m.frames.back().rot[0]) - headingOf(m.frames.front().rot[0]);
    while (d > kPi) d -= 2 * kPi;
    while (d < -kPi) d += 2 * kPi;
    return rad2deg(d);
}
bool bothFeetOffGround(const Motion& m, float minHeight) {
    for (const Pose& p : m.frames) {
        auto l = rig::solePoints(m.skeleton, p, Side::Left), r = rig::solePoints(m.skeleton, p, Side::Right);
        if (std::min(l.heel.y, l.toe.y) > minHeight && std::min(r.heel.y, r.toe.y) > minHeight) return true;
    }
    return false;
}
}  // namespace

TEST_CASE("invalid requests are rejected with a reason") {
    synth::SynthRequest r;
    r.spec = spec("moonwalk_backflip");
    CHECK_FALSE(synth::synthesize(r));
    r.spec = spec("walk");
    r.duration = -1.0f;
    CHECK_FALSE(synth::synthesize(r));
    r.duration = NAN;
    CHECK_FALSE(synth::synthesize(r));
    r.duration = 2.0f;
    Pose bad = Pose::rest();
    bad.root.x = NAN;
    r.start = bad;
    CHECK_FALSE(synth::synthesize(r));
    Pose zeroQ = Pose::rest();
    zeroQ.rot[3] = quat(0, 0, 0, 0);  // normalised to identity, not a crash
    r.start = zeroQ;
    CHECK(synth::synthesize(r));
}

TEST_CASE("walk forward 4 steps moves the root forward by about 4 step lengths") {
    ActionSpec s = spec("walk");
    s.params.count = 4;
    s.params.direction = Direction::Forward;
    Motion m = synthOrDie(s);
    vec3 d = rootDelta(m);
    CHECK(d.z == doctest::Approx(4 * 0.65f).epsilon(0.25));  // step ~0.65 m for this body
    CHECK(std::fabs(d.x) < 0.15f);
    // The contact schedule shows 5 footfalls (4 steps + the closing step).
    int landings = 0;
    for (size_t f = 1; f < m.contacts.size(); ++f)
        for (int s2 = 0; s2 < 2; ++s2) landings += m.contacts[f][s2] && !m.contacts[f - 1][s2];
    CHECK(landings >= 4);
    CHECK(landings <= 6);
}

TEST_CASE("walk backwards moves backwards; sideways moves sideways") {
    ActionSpec s = spec("walk");
    s.params.direction = Direction::Backward;
    vec3 d = rootDelta(synthOrDie(s));
    CHECK(d.z < -0.8f);
    s.params.direction = Direction::Left;
    d = rootDelta(synthOrDie(s));
    CHECK(d.x > 0.5f);  // the character's left is +X
    ActionSpec ss = spec("side_step");
    ss.params.direction = Direction::Right;
    CHECK(rootDelta(synthOrDie(ss)).x < -0.3f);
}

TEST_CASE("turning: left 90 changes the heading by +90 (sign convention: + = left), right by -90") {
    ActionSpec s = spec("turn");
    s.params.direction = Direction::Left;
    s.params.angleDeg = 90;
    Motion m = synthOrDie(s);
    CHECK(headingChangeDeg(m) == doctest::Approx(90).epsilon(15.0 / 90));
    CHECK(glm::length(vec2(rootDelta(m).x, rootDelta(m).z)) < 0.25f);  // on the spot
    s.params.direction = Direction::Right;
    CHECK(headingChangeDeg(synthOrDie(s)) == doctest::Approx(-90).epsilon(15.0 / 90));
    s.params.direction = Direction::Around;
    s.params.angleDeg.reset();
    CHECK(std::fabs(headingChangeDeg(synthOrDie(s))) > 165.0f);
}

TEST_CASE("a circle walk returns near its start, clockwise turns right") {
    for (Direction d : {Direction::Clockwise, Direction::CounterClockwise}) {
        ActionSpec s = spec("walk");
        s.params.direction = d;
        Motion m = synthOrDie(s, 3, std::nullopt, 8.0f);
        vec3 delta = rootDelta(m);
        CHECK(glm::length(vec2(delta.x, delta.z)) < 0.6f);
        // A quarter of the way through, the heading has turned the right way (+ = left).
        float q = headingOf(m.frames[m.numFrames() / 4].rot[0]);
        CHECK((d == Direction::Clockwise ? -q : q) > 0.5f);
    }
}

TEST_CASE("jump has both feet off the ground; running has flight; walking never does") {
    CHECK(bothFeetOffGround(synthOrDie(spec("jump")), 0.08f));
    ActionSpec j = spec("jump");
    j.params.count = 3;
    Motion m3 = synthOrDie(j);
    int flights = 0;
    bool air = false;
    for (const Pose& p : m3.frames) {
        bool a = rig::lowestSole(m3.skeleton, p) > 0.05f;
        flights += a && !air;
        air = a;
    }
    CHECK(flights == 3);
    CHECK(bothFeetOffGround(synthOrDie(spec("run")), 0.02f));
    CHECK_FALSE(bothFeetOffGround(synthOrDie(spec("walk")), 0.02f));
    ActionSpec fwd = spec("jump");
    fwd.params.direction = Direction::Forward;
    CHECK(rootDelta(synthOrDie(fwd)).z > 0.4f);
}

TEST_CASE("walking speed and cadence match human reference figures") {
    Motion m = synthOrDie(spec("walk"), 1, std::nullopt, 6.0f);
    // Speed over the middle third (steady state).
    int a = m.numFrames() / 3, b = 2 * m.numFrames() / 3;
    vec3 d = m.frames[b].root - m.frames[a].root;
    float v = glm::length(vec2(d.x, d.z)) / ((b - a) / m.fps);
    CHECK(v > 1.0f);
    CHECK(v < 1.6f);
    // Pelvis bob a few centimetres.
    float lo = 9, hi = -9;
    for (int f = a; f < b; ++f) {
        lo = std::min(lo, m.frames[f].root.y);
        hi = std::max(hi, m.frames[f].root.y);
    }
    CHECK(hi - lo > 0.015f);
    CHECK(hi - lo < 0.08f);
}

TEST_CASE("plausibility of every locomotion action over several seeds") {
    for (std::string id : {"idle", "walk", "run", "jog", "march", "sneak", "limp", "skip", "side_step", "turn", "spin",
                           "step", "jump", "hop"}) {
        for (uint32_t seed : {1u, 2u, 3u}) {
            CAPTURE(id);
            CAPTURE(seed);
            Motion m = synthOrDie(spec(id), seed);
            Plausibility p = checkPlausibility(m);
            CHECK(p.footSlide < kMaxFootSlide);
            CHECK(p.penetration < kMaxPenetration);
            CHECK_MESSAGE(p.limit.empty(), (id + ": " + p.limit));
            CHECK(p.maxJerk < kMaxJerk);
        }
        // Same seed: identical; another seed: visibly different (idle may differ only a little).
        CHECK(maxJointDifference(synthOrDie(spec(id), 5), synthOrDie(spec(id), 5)) == 0.0f);
        CHECK(maxJointDifference(synthOrDie(spec(id), 5), synthOrDie(spec(id), 6)) > 0.005f);
    }
}

TEST_CASE("locomotion continues from a non-neutral start pose") {
    // Start mid-stride, turned 120 degrees and away from the origin.
    Motion w = synthOrDie(spec("walk"));
    Pose start = w.frames[w.numFrames() / 2];
    start.root += vec3(3, 0, -2);
    start.rot[0] = yawRotation(deg2rad(120)) * start.rot[0];
    Motion m = synthOrDie(spec("walk"), 1, start);
    CHECK(glm::length(m.frames[0].root - start.root) < 0.05f);
    // It walks along its own heading (about 120 + the start's own heading).
    vec3 d = rootDelta(m);
    float dir = std::atan2(d.x, d.z);
    float want = headingOf(start.rot[0]);
    float diff = std::fabs(std::remainder(dir - want, 2 * kPi));
    CHECK(rad2deg(diff) < 25.0f);
    Plausibility p = checkPlausibility(m);
    CHECK(p.penetration < kMaxPenetration);
}
