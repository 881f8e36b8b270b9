// Locomotion and dynamic actions: what a user would notice (distance, direction, heading,
// flight) and plausibility over every action and several seeds.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "core/metrics/naturalness.h"
#include "core/motion/kinematics.h"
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

// The procedural gaits against real captures (issue 12): each figure measured the way
// `bench --naturalness` measures it (core/metrics/naturalness, steady part, 6 s, seeds 1-3) and
// held to the real range that bench prints for the dev and held-back clips (bandai, CMU), widened
// by its 15 % of the range centre: walk foot_clear 0.12-0.20 m; run speed_var 10.1 %, pelvis_yaw
// 4.0-14.7 deg, knee_peak 76.7-110 deg, foot_clear 0.13-0.32 m, arm_swing 0.43-0.56 m.
namespace {
metrics::Figures gaitFigures(const std::string& action, uint32_t seed, Motion* out = nullptr) {
    Motion m = synthOrDie(spec(action), seed, std::nullopt, 6.0f);
    if (out) *out = m;
    return metrics::measureNaturalness(m, 0, true);
}
float fig(const metrics::Figures& f, metrics::Figure k) { return f[static_cast<int>(k)]; }
// Share of frames with both soles off the floor (4 mm: the jog's feet skim low; walking never
// leaves it by 2 cm, tested above), and the mean elbow flexion (arm carriage).
float flightShare(const Motion& m) {
    int n = 0;
    for (const Pose& p : m.frames) {
        auto l = rig::solePoints(m.skeleton, p, Side::Left), r = rig::solePoints(m.skeleton, p, Side::Right);
        n += std::min(l.heel.y, l.toe.y) > 0.004f && std::min(r.heel.y, r.toe.y) > 0.004f;
    }
    return static_cast<float>(n) / static_cast<float>(m.frames.size());
}
float meanElbowDeg(const Motion& m) {
    double s = 0.0;
    for (const Pose& p : m.frames) {
        auto j = jointPositions(m.skeleton, p);
        for (int e : {LeftElbow, RightElbow}) {
            vec3 a = glm::normalize(j[e] - j[e - 2]), b = glm::normalize(j[e + 2] - j[e]);
            s += rad2deg(std::acos(std::clamp(glm::dot(a, b), -1.0f, 1.0f)));
        }
    }
    return static_cast<float>(s / (2.0 * m.frames.size()));
}
}  // namespace

TEST_CASE("procedural walk and run figures lie in the real range on every seed") {
    using metrics::Figure;
    for (uint32_t seed : {1u, 2u, 3u}) {
        CAPTURE(seed);
        metrics::Figures w = gaitFigures("walk", seed);
        CHECK(fig(w, Figure::FootClearance) >= 0.096f);  // the swing fold lifted it to 0.22-0.27 m
        CHECK(fig(w, Figure::FootClearance) <= 0.224f);
        metrics::Figures r = gaitFigures("run", seed);
        CHECK(fig(r, Figure::SpeedVariation) >= 8.6f);
        CHECK(fig(r, Figure::SpeedVariation) <= 11.6f);
        CHECK(fig(r, Figure::PelvisYaw) >= 2.6f);
        CHECK(fig(r, Figure::PelvisYaw) <= 16.1f);
        CHECK(fig(r, Figure::KneePeak) >= 62.7f);
        CHECK(fig(r, Figure::KneePeak) <= 124.0f);
        CHECK(fig(r, Figure::FootClearance) >= 0.096f);
        CHECK(fig(r, Figure::FootClearance) <= 0.354f);
        // Inside the real clips' own range now, not only through the margin (0.37 m on seeds 1 and 3).
        CHECK(fig(r, Figure::ArmSwing) >= 0.43f);
        CHECK(fig(r, Figure::ArmSwing) <= 0.56f);
        CHECK(fig(r, Figure::ShoulderYaw) >= 13.1f);
        CHECK(fig(r, Figure::ShoulderYaw) <= 27.6f);
        // The swing knee folds to ~100 degrees, peaking later, so the joint-rate bound no longer lags
        // its extension before the strike: 0.73 cm/frame on seed 1 against the widened real 0.71.
        CHECK(fig(r, Figure::KneePeak) <= 110.0f);
        CHECK(fig(r, Figure::FootSlide) <= 0.71f);
    }
}

TEST_CASE("jog keeps its bounds and sits between walk and run in flight, knee lift and arm carriage") {
    using metrics::Figure;
    for (uint32_t seed : {1u, 2u, 3u}) {
        CAPTURE(seed);
        Motion mw, mj, mr;  // the walk's flight is covered at 2 cm by the test above
        metrics::Figures w = gaitFigures("walk", seed, &mw), j = gaitFigures("jog", seed, &mj), r = gaitFigures("run", seed, &mr);
        // Landing on a bent knee: the straight-knee strike slid the heel 2-4 cm a frame (0.50-0.83 cm/frame).
        CHECK(fig(j, Figure::FootSlide) <= metrics::absoluteBound(Figure::FootSlide));
        CHECK(fig(j, Figure::KneeStepMax) <= metrics::absoluteBound(Figure::KneeStepMax));
        CHECK(flightShare(mj) > 0.02f);
        CHECK(flightShare(mj) < flightShare(mr));
        CHECK(fig(j, Figure::KneePeak) > fig(w, Figure::KneePeak) + 10.0f);
        CHECK(fig(j, Figure::KneePeak) < fig(r, Figure::KneePeak) - 10.0f);
        CHECK(meanElbowDeg(mj) > meanElbowDeg(mw) + 10.0f);
        CHECK(meanElbowDeg(mj) < meanElbowDeg(mr));
    }
}

// A walk that starts at the foot of a stair descent walks on that floor: the synthesizer runs the
// action on the start's own floor (its soles more than 10 cm below y = 0) instead of the gait and
// the ground clamp lifting the body back to the upper floor (0.68 m in the first second).
TEST_CASE("a walk after a stair descent stays on the lower floor") {
    ActionSpec down = spec("climb_stairs");
    down.params.direction = Direction::Down;
    for (uint32_t seed : {1u, 2u, 3u}) {
        CAPTURE(seed);
        Motion d = synthOrDie(down, seed);
        const float floorY = rig::lowestSole(d.skeleton, d.frames.back());
        REQUIRE(floorY < -0.4f);
        Motion w = synthOrDie(spec("walk"), seed, d.frames.back(), 3.0f);
        const float y0 = w.frames.front().root.y;
        CHECK(y0 == doctest::Approx(d.frames.back().root.y).epsilon(0.001));
        float high = -1e9f, lowest = 1e9f;
        for (const Pose& p : w.frames) {
            high = std::max(high, p.root.y);
            lowest = std::min(lowest, rig::lowestSole(w.skeleton, p));
        }
        // The pelvis stays at walking height over the lower floor (0.95 m standing), no climb.
        CHECK(high - floorY < 0.96f);
        CHECK(lowest > floorY - 0.01f);       // nothing sinks through the lower floor
        CHECK(lowest < floorY + 0.01f);       // and the feet stand on it
        vec3 travel = rootDelta(w);
        CHECK(std::hypot(travel.x, travel.z) > 1.5f);  // still a walk
    }
}
